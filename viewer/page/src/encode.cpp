// Small encoders of the page: base64, poses, HTML and <script> escaping,
// file reading.
#include <cctype>
#include <charconv>
#include <fstream>
#include <iterator>
#include <sstream>

#include "parts.h"

namespace fulcrum::view {

ViewError::ViewError(Kind kind, const std::string& what) : std::runtime_error(io::oneLine(what)), kind_(kind) {}

namespace detail {

void inputError(const std::string& what) { throw ViewError(ViewError::Kind::Input, what); }
void usageError(const std::string& what) { throw ViewError(ViewError::Kind::Usage, what); }

std::string base64(const void* data, std::size_t n) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < n; i += 3) {
    const std::uint32_t x = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    out += abc[(x >> 18) & 63];
    out += abc[(x >> 12) & 63];
    out += abc[(x >> 6) & 63];
    out += abc[x & 63];
  }
  if (i + 1 == n) {
    const std::uint32_t x = p[i] << 16;
    out += abc[(x >> 18) & 63];
    out += abc[(x >> 12) & 63];
    out += "==";
  } else if (i + 2 == n) {
    const std::uint32_t x = (p[i] << 16) | (p[i + 1] << 8);
    out += abc[(x >> 18) & 63];
    out += abc[(x >> 12) & 63];
    out += abc[(x >> 6) & 63];
    out += '=';
  }
  return out;
}

void pushPose(std::vector<float>& out, const Transform& X) {
  const Quat q(X.R);
  for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(X.p[k]));
  out.push_back(static_cast<float>(q.x()));
  out.push_back(static_cast<float>(q.y()));
  out.push_back(static_cast<float>(q.z()));
  out.push_back(static_cast<float>(q.w()));
}

json poseJson(const Transform& X) {
  const Quat q(X.R);
  return json::array({X.p.x(), X.p.y(), X.p.z(), q.x(), q.y(), q.z(), q.w()});
}

std::string htmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

void replaceAll(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
}

// "</script" and "<!--" can only occur inside JS strings, comments or
// regexps, where "<\/" and "<\!--" mean the same.
std::string scriptSafe(std::string s) {
  for (std::size_t at = s.find("</"); at != std::string::npos; at = s.find("</", at + 2)) {
    std::string word = s.substr(at + 2, 6);
    for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (word == "script") s.replace(at, 2, "<\\/");
  }
  replaceAll(s, "<!--", "<\\!--");
  return s;
}

std::string readText(const std::string& path, const std::string& what) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) inputError(path + ": cannot open " + what + ": no such file");
  if (!fs::is_regular_file(st)) inputError(path + ": cannot read " + what + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) inputError(path + ": cannot open " + what);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) inputError(path + ": cannot read " + what);
  return s;
}

std::string fmt(double x) {
  char b[40];
  const auto r = std::to_chars(b, b + sizeof b, x);
  return std::string(b, r.ptr);
}

}  // namespace detail
}  // namespace fulcrum::view
