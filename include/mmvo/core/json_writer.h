// Minimal streaming JSON writer for reports (stats, evaluation results). Keys keep insertion order.
//
//   JsonWriter w;
//   w.BeginObject();
//   w.Key("frames").Value(200);
//   w.Key("stages").BeginObject(); ... w.EndObject();
//   w.EndObject();
//   std::string text = w.str();
#pragma once

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace mmvo {

class JsonWriter {
 public:
  JsonWriter& BeginObject();
  JsonWriter& EndObject();
  JsonWriter& BeginArray();
  JsonWriter& EndArray();
  JsonWriter& Key(const std::string& key);
  JsonWriter& Value(double x);  // non-finite numbers are written as null
  JsonWriter& Value(int x);
  JsonWriter& Value(long long x);
  JsonWriter& Value(bool x);
  JsonWriter& Value(const std::string& s);
  JsonWriter& Value(const char* s) { return Value(std::string(s)); }
  JsonWriter& Null();
  std::string str() const { return out_.str(); }

 private:
  void BeforeValue();
  std::ostringstream out_;
  std::vector<bool> first_;  // per open container: no element written yet
  bool after_key_ = false;
};

// Escapes a string for JSON (quotes included).
std::string JsonQuote(const std::string& s);

// Writes `text` to `path` atomically enough for reports (write then rename; a path that exists and
// is not a regular file, such as a device, is written directly); throws IoError naming the path.
void WriteTextFile(const std::string& path, const std::string& text);

// An output file opened (created, truncated) when constructed, so that a path that cannot be
// written fails before the work whose result it will hold; Write writes and flushes. Both throw
// IoError naming the path and the system's reason.
class TextFileOutput {
 public:
  explicit TextFileOutput(const std::string& path);
  void Write(const std::string& text);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace mmvo
