#include "invalid_field.hpp"

#include "wheelset/case/work_estimate.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::server {

namespace {
constexpr char kEscape = '%';
constexpr unsigned char kFirstPrintable = 0x20, kLastPrintable = 0x7E;  // gRPC's rule for metadata values
constexpr const char* kHexDigits = "0123456789ABCDEF";

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}
}  // namespace

std::string invalidFieldOfCurrentException() {
  try {
    throw;
  } catch (const ValidationError& e) {
    return e.field();
  } catch (const BudgetError& e) {
    return e.field();
  } catch (...) {
    return "";
  }
}

std::string encodeMetadataText(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= kFirstPrintable && c <= kLastPrintable && ch != kEscape) {
      out += ch;
    } else {
      out += kEscape;
      out += kHexDigits[c >> 4];
      out += kHexDigits[c & 0xF];
    }
  }
  return out;
}

std::string decodeMetadataText(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == kEscape && i + 2 < text.size()) {
      const int hi = hexValue(text[i + 1]), lo = hexValue(text[i + 2]);
      if (hi >= 0 && lo >= 0) {
        out += static_cast<char>(hi * 16 + lo);
        i += 2;
        continue;
      }
    }
    out += text[i];
  }
  return out;
}

}  // namespace wheelset::server
