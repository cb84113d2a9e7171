#include "bag_records.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <set>
#include <vector>

#include "mmvo/core/error.h"

namespace mmvo_ros::detail {
namespace {

// Chunks larger than this (uncompressed) are refused: rosbag would allocate what a damaged length
// field says (a 2.3 GB allocation was the fuzzer's first finding). Recorders write chunks of
// 768 KiB by default, and a single 4K RGB image is 25 MB.
constexpr uint64_t kMaxChunkBytes = 256ull << 20;
constexpr uint64_t kMaxHeaderBytes = 16ull << 20;

// Record ops of the rosbag 2.0 format.
constexpr int kOpMessageDefinition = 0x01;  // format 1.2 only; rosbag still skips it in chunks
constexpr int kOpMessageData = 0x02;
constexpr int kOpBagHeader = 0x03;
constexpr int kOpIndexData = 0x04;
constexpr int kOpChunk = 0x05;
constexpr int kOpChunkInfo = 0x06;
constexpr int kOpConnection = 0x07;

uint32_t Le32(const unsigned char* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 | static_cast<uint32_t>(p[2]) << 16 |
         static_cast<uint32_t>(p[3]) << 24;
}
uint64_t Le64(const unsigned char* p) { return Le32(p) | static_cast<uint64_t>(Le32(p + 4)) << 32; }

// The fields of a record header that the check needs.
struct Fields {
  int op = -1;
  bool has_index_pos = false, has_size = false, has_chunk_pos = false, has_count = false, has_ver = false;
  uint64_t index_pos = 0, chunk_pos = 0;
  uint32_t size = 0, count = 0, ver = 0;
  std::string compression;
};

// Parses name=value fields, each after its 4-byte length; false when a field runs past the header.
bool ParseFields(const unsigned char* h, size_t n, Fields* out) {
  for (size_t f = 0; f < n;) {
    if (n - f < 4) return false;
    const size_t len = Le32(h + f);
    f += 4;
    if (len > n - f) return false;
    const unsigned char* field = h + f;
    const auto* eq = static_cast<const unsigned char*>(std::memchr(field, '=', len));
    if (eq != nullptr) {
      const std::string name(reinterpret_cast<const char*>(field), static_cast<size_t>(eq - field));
      const size_t value_len = len - static_cast<size_t>(eq - field) - 1;
      const unsigned char* v = eq + 1;
      if (name == "op" && value_len == 1) out->op = v[0];
      if (name == "index_pos" && value_len == 8) out->has_index_pos = true, out->index_pos = Le64(v);
      if (name == "chunk_pos" && value_len == 8) out->has_chunk_pos = true, out->chunk_pos = Le64(v);
      if (name == "size" && value_len == 4) out->has_size = true, out->size = Le32(v);
      if (name == "count" && value_len == 4) out->has_count = true, out->count = Le32(v);
      if (name == "ver" && value_len == 4) out->has_ver = true, out->ver = Le32(v);
      if (name == "compression") out->compression.assign(reinterpret_cast<const char*>(v), value_len);
    }
    f += len;
  }
  return true;
}

class BagWalker {
 public:
  explicit BagWalker(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw mmvo::IoError(path + ": cannot open the rosbag");
    in_.seekg(0, std::ios::end);
    size_ = static_cast<uint64_t>(in_.tellg());
    in_.seekg(0);
  }

  void Run() {
    static const std::string kMagic = "#ROSBAG V2.0\n";
    std::string magic(kMagic.size(), '\0');
    in_.read(&magic[0], static_cast<std::streamsize>(magic.size()));
    if (!in_ || magic != kMagic) {
      throw mmvo::IoError(path_ + ": not a readable rosbag (no '#ROSBAG V2.0' line: only format 2.0 is read)");
    }
    uint64_t pos = kMagic.size();
    while (pos < size_) {
      records_.insert(pos);
      pos = Record(pos);
    }
    // rosbag seeks to the index and reads records from there: it must be where one starts.
    if (has_index_pos_ && index_pos_ != 0 && records_.count(index_pos_) == 0) {
      throw Damaged(index_at_, "(the bag header) points its index to byte " + std::to_string(index_pos_) +
                                   ", where no record starts");
    }
    for (const auto& [at, chunk_pos] : chunk_infos_) {
      if (chunks_.count(chunk_pos) == 0) {
        throw Damaged(
            at, "(chunk information) points to byte " + std::to_string(chunk_pos) + ", where no chunk record starts");
      }
    }
  }

 private:
  struct Chunk {
    uint64_t data_pos = 0;  // file position of the chunk's data
    uint32_t size = 0;      // uncompressed size
    bool uncompressed = false;
  };

  mmvo::IoError Damaged(uint64_t at, const std::string& what) const {
    return mmvo::IoError(path_ + ": damaged rosbag: the record at byte " + std::to_string(at) + " " + what +
                         "; if the recording was cut short, `rosbag reindex` on a copy of it may rebuild its index");
  }

  void Read(uint64_t pos, void* out, size_t n) {
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(pos));
    in_.read(static_cast<char*>(out), static_cast<std::streamsize>(n));
    if (!in_)
      throw mmvo::IoError(path_ + ": cannot read " + std::to_string(n) + " bytes at byte " + std::to_string(pos));
  }

  // The top-level record at `at`; returns the position after it.
  uint64_t Record(uint64_t at) {
    uint64_t pos = at;
    unsigned char len[4];
    if (size_ - pos < 4) throw Damaged(at, "is cut off");
    Read(pos, len, 4);
    const uint64_t header_len = Le32(len);
    pos += 4;
    if (header_len > size_ - pos || header_len > kMaxHeaderBytes) {
      throw Damaged(at, "claims a " + std::to_string(header_len) + "-byte header; " + std::to_string(size_ - pos) +
                            " bytes are left");
    }
    header_.resize(static_cast<size_t>(header_len));
    if (header_len > 0) Read(pos, header_.data(), header_.size());
    pos += header_len;
    Fields f;
    if (!ParseFields(header_.data(), header_.size(), &f))
      throw Damaged(at, "has a header field cut off or longer than its header");
    if (size_ - pos < 4) throw Damaged(at, "has no data length");
    Read(pos, len, 4);
    const uint64_t data_len = Le32(len);
    pos += 4;
    if (data_len > size_ - pos) {
      throw Damaged(at, "claims " + std::to_string(data_len) + " bytes of data; " + std::to_string(size_ - pos) +
                            " bytes are left");
    }
    if (f.op == kOpBagHeader && f.has_index_pos) {
      if (f.index_pos > size_) {
        throw Damaged(at, "(the bag header) points its index to byte " + std::to_string(f.index_pos) +
                              ", past the end (" + std::to_string(size_) + " bytes)");
      }
      has_index_pos_ = true;
      index_pos_ = f.index_pos;
      index_at_ = at;
    }
    if (f.op == kOpChunk) {
      if (f.has_size && f.size > kMaxChunkBytes) {
        throw Damaged(at, "is a chunk of " + std::to_string(f.size) +
                              " bytes uncompressed; MMVO reads chunks of up to " +
                              std::to_string(kMaxChunkBytes >> 20) + " MiB");
      }
      Chunk c;
      c.data_pos = pos;
      c.size = f.size;
      c.uncompressed = f.compression == "none";
      if (c.uncompressed && f.has_size && f.size != data_len) {
        throw Damaged(at, "is an uncompressed chunk of " + std::to_string(data_len) + " bytes that declares " +
                              std::to_string(f.size));
      }
      chunks_.insert(at);
      last_chunk_ = c;
      has_chunk_ = true;
    }
    if (f.op == kOpChunkInfo) {
      if (!f.has_chunk_pos) throw Damaged(at, "(chunk information) has no chunk_pos");
      chunk_infos_.emplace_back(at, f.chunk_pos);
    }
    if (f.op == kOpIndexData) IndexData(at, f, pos, data_len);
    if (f.op == kOpConnection) {
      // A connection's data is itself a field list (topic, type, md5sum, message definition), parsed
      // by ros::Header::parse, which trusts every field's length.
      if (data_len > kMaxHeaderBytes)
        throw Damaged(at, "(a connection) has " + std::to_string(data_len) + " bytes of data");
      std::vector<unsigned char> fields(static_cast<size_t>(data_len));
      if (data_len > 0) Read(pos, fields.data(), fields.size());
      Fields unused;
      if (!ParseFields(fields.data(), fields.size(), &unused)) {
        throw Damaged(at, "(a connection) has a field cut off or longer than its data");
      }
    }
    return pos + data_len;
  }

  // An index-data record: `count` entries of (time: 8 bytes, offset into the chunk: 4 bytes).
  void IndexData(uint64_t at, const Fields& f, uint64_t data_pos, uint64_t data_len) {
    if (!has_chunk_) throw Damaged(at, "(index data) follows no chunk");
    if (f.has_ver && f.ver != 1) throw Damaged(at, "(index data) has version " + std::to_string(f.ver) + "; 1 is read");
    if (!f.has_count || static_cast<uint64_t>(f.count) * 12 != data_len) {
      throw Damaged(at, "(index data) declares " + (f.has_count ? std::to_string(f.count) : std::string("no")) +
                            " entries in " + std::to_string(data_len) + " bytes (12 bytes each)");
    }
    std::vector<unsigned char> entries(static_cast<size_t>(data_len));
    if (data_len > 0) Read(data_pos, entries.data(), entries.size());
    for (uint32_t e = 0; e < f.count; ++e) {
      const uint32_t offset = Le32(&entries[e * 12 + 8]);
      if (offset >= last_chunk_.size) {
        throw Damaged(at, "(index data) entry " + std::to_string(e) + " points to byte " + std::to_string(offset) +
                              " of a chunk of " + std::to_string(last_chunk_.size) + " bytes");
      }
      if (last_chunk_.uncompressed) MessageInChunk(at, e, offset);
    }
  }

  // The records rosbag reads at `offset` of the last (uncompressed) chunk: connection records are
  // skipped, and a message must follow, all inside the chunk.
  void MessageInChunk(uint64_t at, uint32_t entry, uint64_t offset) {
    const uint64_t end = last_chunk_.size;
    const auto bad = [&](const std::string& what) {
      return Damaged(at, "(index data) entry " + std::to_string(entry) + ": " + what);
    };
    for (int records = 0;; ++records) {
      if (records > 1000) throw bad("more than 1000 records before its message");
      unsigned char len[4];
      if (end - offset < 4) throw bad("the record at chunk byte " + std::to_string(offset) + " is cut off");
      Read(last_chunk_.data_pos + offset, len, 4);
      const uint64_t header_len = Le32(len);
      if (header_len > end - offset - 4)
        throw bad("the record at chunk byte " + std::to_string(offset) + " has a header past the chunk");
      header_.resize(static_cast<size_t>(header_len));
      if (header_len > 0) Read(last_chunk_.data_pos + offset + 4, header_.data(), header_.size());
      Fields f;
      if (!ParseFields(header_.data(), header_.size(), &f))
        throw bad("the record at chunk byte " + std::to_string(offset) + " has a damaged header");
      const uint64_t after_header = offset + 4 + header_len;
      if (end - after_header < 4)
        throw bad("the record at chunk byte " + std::to_string(offset) + " has no data length");
      Read(last_chunk_.data_pos + after_header, len, 4);
      const uint64_t data_len = Le32(len);
      if (data_len > end - after_header - 4)
        throw bad("the record at chunk byte " + std::to_string(offset) + " has data past the chunk");
      if (f.op == kOpMessageData) return;
      if (f.op != kOpConnection && f.op != kOpMessageDefinition) {
        throw bad("points to a record of op " + std::to_string(f.op) + ", not a message");
      }
      offset = after_header + 4 + data_len;
    }
  }

  std::string path_;
  std::ifstream in_;
  uint64_t size_ = 0;
  std::vector<unsigned char> header_;
  std::set<uint64_t> records_;  // positions of all records
  std::set<uint64_t> chunks_;   // positions of the chunk records
  bool has_index_pos_ = false;
  uint64_t index_pos_ = 0, index_at_ = 0;
  std::vector<std::pair<uint64_t, uint64_t>> chunk_infos_;  // (record position, chunk_pos)
  Chunk last_chunk_;
  bool has_chunk_ = false;
};

}  // namespace

void CheckBagRecords(const std::string& path) { BagWalker(path).Run(); }

}  // namespace mmvo_ros::detail
