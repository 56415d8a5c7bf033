#include "fulcrum/engine/numbers.h"

#include <charconv>
#include <system_error>

namespace fulcrum {

NumberStatus parseNumber(std::string_view text, double& x) {
  std::string_view s = text;
  // strtod accepts a leading '+', from_chars does not.
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  if (s.empty()) return NumberStatus::NotANumber;
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range && r.ptr == s.data() + s.size()) return NumberStatus::OutOfRange;
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return NumberStatus::NotANumber;
  x = v;
  return NumberStatus::Ok;
}

std::string formatGeneral(double x, int precision) {
  char b[64];
  const auto r = std::to_chars(b, b + sizeof b, x, std::chars_format::general, precision);
  return std::string(b, r.ptr);
}

std::string formatFixed(double x, int decimals) {
  char b[400];  // 1e308 in fixed notation with a few decimals
  const auto r = std::to_chars(b, b + sizeof b, x, std::chars_format::fixed, decimals);
  if (r.ec != std::errc()) return formatGeneral(x, 17);
  return std::string(b, r.ptr);
}

}  // namespace fulcrum
