// The record-level check of a rosbag 2.0 file that runs before rosbag reads it. Internal to the ROS
// adapter (bag_sequence.cc).
#pragma once

#include <string>

namespace mmvo_ros::detail {

// Walks the bag's record stream and throws mmvo::IoError naming the file and the byte offset when a
// length or position that rosbag would trust is impossible:
//   - every record's header and data lengths fit in the file, every header field in its header;
//   - the bag header's index position is where a record starts (rosbag reads records from there);
//   - a chunk declares at most 256 MiB uncompressed (rosbag allocates what it says);
//   - every chunk-info record points at a chunk record of the stream; every connection record's
//     data (a field list) has its fields inside it;
//   - the index-data records after a chunk hold `count` 12-byte entries, and every entry's offset
//     lies inside the chunk; for an uncompressed chunk, the records rosbag reads there (connection
//     records, then the message) lie inside the chunk too. rosbag reads these without bounds
//     checks: a damaged offset was a segmentation fault inside rosbag (fuzz target `rosbag`).
// Compressed chunks (bz2, lz4) are checked as far as their declared sizes; their payload is
// rosbag's decompressor's to verify.
void CheckBagRecords(const std::string& path);

}  // namespace mmvo_ros::detail
