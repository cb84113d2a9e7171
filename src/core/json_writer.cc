#include "mmvo/core/json_writer.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>

#include "mmvo/core/error.h"

namespace mmvo {

std::string JsonQuote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

void JsonWriter::BeforeValue() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (!first_.empty()) {
    if (!first_.back()) out_ << ",";
    first_.back() = false;
  }
}

JsonWriter& JsonWriter::BeginObject() {
  BeforeValue();
  out_ << "{";
  first_.push_back(true);
  return *this;
}
JsonWriter& JsonWriter::EndObject() {
  out_ << "}";
  first_.pop_back();
  return *this;
}
JsonWriter& JsonWriter::BeginArray() {
  BeforeValue();
  out_ << "[";
  first_.push_back(true);
  return *this;
}
JsonWriter& JsonWriter::EndArray() {
  out_ << "]";
  first_.pop_back();
  return *this;
}
JsonWriter& JsonWriter::Key(const std::string& key) {
  BeforeValue();
  out_ << JsonQuote(key) << ":";
  after_key_ = true;
  return *this;
}
JsonWriter& JsonWriter::Value(double x) {
  BeforeValue();
  if (std::isfinite(x)) {
    out_ << std::setprecision(10) << x;
  } else {
    out_ << "null";
  }
  return *this;
}
JsonWriter& JsonWriter::Value(int x) {
  BeforeValue();
  out_ << x;
  return *this;
}
JsonWriter& JsonWriter::Value(long long x) {
  BeforeValue();
  out_ << x;
  return *this;
}
JsonWriter& JsonWriter::Value(bool x) {
  BeforeValue();
  out_ << (x ? "true" : "false");
  return *this;
}
JsonWriter& JsonWriter::Value(const std::string& s) {
  BeforeValue();
  out_ << JsonQuote(s);
  return *this;
}
JsonWriter& JsonWriter::Null() {
  BeforeValue();
  out_ << "null";
  return *this;
}

void WriteTextFile(const std::string& path, const std::string& text) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    TextFileOutput(path).Write(text);  // a device or pipe: no temporary beside it
    return;
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw IoError(path, 0, std::string("cannot open for writing: ") + std::strerror(errno));
    out << text;
    out.flush();
    if (!out) throw IoError(path, 0, "write failed (disk full?)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    throw IoError(path, 0, "cannot rename " + tmp + ": " + std::strerror(errno));
  }
}

TextFileOutput::TextFileOutput(const std::string& path) : path_(path), out_(path) {
  if (!out_) throw IoError(path, 0, std::string("cannot open for writing: ") + std::strerror(errno));
}

void TextFileOutput::Write(const std::string& text) {
  out_ << text;
  out_.flush();
  if (!out_) throw IoError(path_, 0, "write failed (disk full?)");
}

}  // namespace mmvo
