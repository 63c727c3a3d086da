#include "json_writer.hpp"

#include <cmath>

namespace spanshade::bench {

void JsonWriter::separate() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (!first_.empty()) {
    if (!first_.back()) std::fputc(',', out_);
    first_.back() = false;
    std::fputc('\n', out_);
    for (std::size_t i = 0; i < first_.size(); ++i) std::fputs("  ", out_);
  }
}

void JsonWriter::begin_object() {
  separate();
  std::fputc('{', out_);
  first_.push_back(true);
}

void JsonWriter::end_object() {
  const bool empty = first_.back();
  first_.pop_back();
  if (!empty) {
    std::fputc('\n', out_);
    for (std::size_t i = 0; i < first_.size(); ++i) std::fputs("  ", out_);
  }
  std::fputc('}', out_);
  if (first_.empty()) std::fputc('\n', out_);
}

void JsonWriter::begin_array() {
  separate();
  std::fputc('[', out_);
  first_.push_back(true);
}

void JsonWriter::end_array() {
  const bool empty = first_.back();
  first_.pop_back();
  if (!empty) {
    std::fputc('\n', out_);
    for (std::size_t i = 0; i < first_.size(); ++i) std::fputs("  ", out_);
  }
  std::fputc(']', out_);
}

void JsonWriter::key(const char* k) {
  value(std::string(k));
  std::fputs(": ", out_);
  after_key_ = true;
}

void JsonWriter::value(const std::string& s) {
  separate();
  std::fputc('"', out_);
  for (unsigned char c : s) {
    switch (c) {
      case '"': std::fputs("\\\"", out_); break;
      case '\\': std::fputs("\\\\", out_); break;
      case '\n': std::fputs("\\n", out_); break;
      case '\t': std::fputs("\\t", out_); break;
      case '\r': std::fputs("\\r", out_); break;
      default:
        if (c < 0x20) {
          std::fprintf(out_, "\\u%04x", c);
        } else {
          std::fputc(c, out_);
        }
    }
  }
  std::fputc('"', out_);
}

void JsonWriter::value(double x) {
  if (!std::isfinite(x)) {
    null();
    return;
  }
  separate();
  std::fprintf(out_, "%.9g", x);
}

void JsonWriter::value(long long x) {
  separate();
  std::fprintf(out_, "%lld", x);
}

void JsonWriter::value(bool b) {
  separate();
  std::fputs(b ? "true" : "false", out_);
}

void JsonWriter::null() {
  separate();
  std::fputs("null", out_);
}

}  // namespace spanshade::bench
