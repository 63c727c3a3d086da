// A minimal streaming JSON writer for the benchmark output: objects, arrays, strings, numbers and null.
// Non-finite numbers are written as null (JSON has no Inf/NaN). Commas are placed automatically.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace spanshade::bench {

class JsonWriter {
 public:
  explicit JsonWriter(std::FILE* out) : out_(out) {}
  void begin_object();
  void end_object();
  void begin_array();
  void end_array();
  void key(const char* k);  // inside an object, before its value
  void value(const std::string& s);
  void value(const char* s) { value(std::string(s)); }
  void value(double x);
  void value(long long x);
  void value(int x) { value(static_cast<long long>(x)); }
  void value(bool b);
  void null();

 private:
  void separate();  // a comma unless this is the first element, and the indentation
  std::FILE* out_;
  std::vector<bool> first_;  // one per open container: nothing written into it yet
  bool after_key_ = false;
};

}  // namespace spanshade::bench
