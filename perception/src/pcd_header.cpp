#include "graspga/perception/pcd_header.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cctype>
#include <cstring>
#include <fstream>
#include <sstream>

#include "graspga/core/error.hpp"

namespace graspga {

namespace {

constexpr std::size_t kMaxHeaderBytes = 1 << 16;
constexpr std::size_t kMaxFields = 256;
constexpr std::uint64_t kMaxCount = 1 << 16;          // values of one field per point
constexpr std::uint64_t kMaxPointStep = 1 << 20;      // bytes per point
constexpr std::uint64_t kMaxCompressionRatio = 1000;  // LZF does not come near it
constexpr std::uint64_t kMaxPoints = 200'000'000;     // 2.4 GB of coordinates

[[noreturn]] void bad(const std::string& path, int line, const std::string& what) {
  throw Error(ErrorKind::kBadInput,
              path + (line > 0 ? ": header line " + std::to_string(line) : std::string()) + ": " + what);
}

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

/// A whole unsigned decimal number, at most `max`.
bool parse_uint(const std::string& s, std::uint64_t max, std::uint64_t& out) {
  if (s.empty() || s.size() > 20) return false;
  std::uint64_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    const std::uint64_t d = static_cast<std::uint64_t>(c - '0');
    if (v > (max - d) / 10) return false;
    v = v * 10 + d;
  }
  out = v;
  return true;
}

bool parse_finite(const std::string& s) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return errno == 0 && end == s.c_str() + s.size() && std::isfinite(v);
}

}  // namespace

PcdHeader check_pcd_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) bad(path, 0, "cannot be opened");
  in.seekg(0, std::ios::end);
  PcdHeader h;
  h.file_bytes = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  std::string head(std::min<std::uint64_t>(h.file_bytes, kMaxHeaderBytes), '\0');
  in.read(&head[0], static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));

  bool have_fields = false, have_size = false, have_type = false, have_count = false, have_width = false,
       have_height = false, have_points = false;
  std::size_t pos = 0;
  int line_no = 0;
  while (h.data.empty()) {
    const std::size_t eol = head.find('\n', pos);
    if (eol == std::string::npos)
      bad(path, 0,
          "not a PCD file: no DATA line in the first " + std::to_string(head.size()) +
              " bytes (expected a header of VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, "
              "POINTS and DATA lines)");
    std::string line = head.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::vector<std::string> w = words(line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string& key = w[0];
    const std::size_t n = w.size() - 1;
    auto need_fields = [&] {
      if (!have_fields) bad(path, line_no, key + " before FIELDS");
      if (n != h.fields.size())
        bad(path, line_no,
            key + " has " + std::to_string(n) + " entries, FIELDS has " + std::to_string(h.fields.size()));
    };
    auto one_number = [&](std::uint64_t max) {
      std::uint64_t v = 0;
      if (n != 1 || !parse_uint(w[1], max, v))
        bad(path, line_no,
            key + " expects one whole number up to " + std::to_string(max) + ", found '" +
                line.substr(std::min(line.size(), key.size())) + "'");
      return v;
    };
    if (key == "VERSION") {
      if (n != 1) bad(path, line_no, "VERSION expects one value");
    } else if (key == "FIELDS") {
      if (have_fields) bad(path, line_no, "a second FIELDS line");
      if (n == 0 || n > kMaxFields) bad(path, line_no, "FIELDS expects 1 to 256 names, found " + std::to_string(n));
      for (std::size_t i = 1; i <= n; ++i) h.fields.push_back({w[i], 4, 'F', 1});
      have_fields = true;
    } else if (key == "SIZE") {
      need_fields();
      for (std::size_t i = 0; i < n; ++i) {
        const std::string& s = w[i + 1];
        if (s != "1" && s != "2" && s != "4" && s != "8")
          bad(path, line_no, "SIZE of field '" + h.fields[i].name + "' must be 1, 2, 4 or 8, found '" + s + "'");
        h.fields[i].size = s[0] - '0';
      }
      have_size = true;
    } else if (key == "TYPE") {
      need_fields();
      for (std::size_t i = 0; i < n; ++i) {
        const std::string& t = w[i + 1];
        if (t != "I" && t != "U" && t != "F")
          bad(path, line_no, "TYPE of field '" + h.fields[i].name + "' must be I, U or F, found '" + t + "'");
        h.fields[i].type = t[0];
      }
      have_type = true;
    } else if (key == "COUNT") {
      need_fields();
      for (std::size_t i = 0; i < n; ++i) {
        std::uint64_t c = 0;
        if (!parse_uint(w[i + 1], kMaxCount, c) || c == 0)
          bad(path, line_no,
              "COUNT of field '" + h.fields[i].name + "' must be a whole number from 1 to " +
                  std::to_string(kMaxCount) + ", found '" + w[i + 1] + "'");
        h.fields[i].count = static_cast<int>(c);
      }
      have_count = true;
    } else if (key == "WIDTH") {
      h.width = one_number(0xffffffffu);
      have_width = true;
    } else if (key == "HEIGHT") {
      h.height = one_number(0xffffffffu);
      have_height = true;
    } else if (key == "POINTS") {
      h.points = one_number(0xffffffffu);
      have_points = true;
    } else if (key == "VIEWPOINT") {
      if (n != 7) bad(path, line_no, "VIEWPOINT expects 7 numbers (tx ty tz qw qx qy qz), found " + std::to_string(n));
      for (std::size_t i = 1; i <= n; ++i)
        if (!parse_finite(w[i])) bad(path, line_no, "VIEWPOINT value '" + w[i] + "' is not a finite number");
      for (std::size_t i = 1; i <= n; ++i) h.viewpoint[i - 1] = std::strtod(w[i].c_str(), nullptr);
      h.has_viewpoint = true;
    } else if (key == "DATA") {
      if (n != 1 || (w[1] != "ascii" && w[1] != "binary" && w[1] != "binary_compressed"))
        bad(path, line_no, "DATA expects ascii, binary or binary_compressed, found '" + line.substr(4) + "'");
      h.data = w[1];
    } else {
      bad(path, line_no, "unknown header line '" + line.substr(0, 40) + "'");
    }
  }
  h.header_bytes = pos;
  const char* missing = !have_fields   ? "FIELDS"
                        : !have_size   ? "SIZE"
                        : !have_type   ? "TYPE"
                        : !have_width  ? "WIDTH"
                        : !have_height ? "HEIGHT"
                        : !have_points ? "POINTS"
                                       : nullptr;
  if (missing) bad(path, 0, std::string("the header has no ") + missing + " line");
  (void)have_count;  // COUNT is optional: 1 per field
  for (const auto& f : h.fields) {
    if (f.type == 'F' && f.size != 4 && f.size != 8)
      bad(path, 0, "field '" + f.name + "' is a float of " + std::to_string(f.size) + " bytes (expected 4 or 8)");
    h.point_step += static_cast<std::uint64_t>(f.size) * static_cast<std::uint64_t>(f.count);
  }
  if (h.point_step > kMaxPointStep)
    bad(path, 0,
        "a point of " + std::to_string(h.point_step) + " bytes (at most " + std::to_string(kMaxPointStep) + ")");
  if (h.width * h.height != h.points)  // both at most 2^32 - 1: no overflow
    bad(path, 0,
        "WIDTH x HEIGHT = " + std::to_string(h.width) + " x " + std::to_string(h.height) +
            " is not POINTS = " + std::to_string(h.points));
  if (h.points > kMaxPoints)
    bad(path, 0, "POINTS " + std::to_string(h.points) + " (at most " + std::to_string(kMaxPoints) + ")");
  const std::uint64_t rest = h.file_bytes - h.header_bytes;
  if (h.points == 0) return h;
  if (h.data == "binary") {
    if (h.points > rest / h.point_step)
      bad(path, 0,
          "truncated: the header declares " + std::to_string(h.points) + " points of " + std::to_string(h.point_step) +
              " bytes, the file holds " + std::to_string(rest) + " bytes of data");
  } else if (h.data == "binary_compressed") {
    if (rest < 8) bad(path, 0, "truncated: no compressed sizes after the header");
    std::uint32_t sizes[2];
    in.clear();
    in.seekg(static_cast<std::streamoff>(h.header_bytes));
    in.read(reinterpret_cast<char*>(sizes), 8);
    if (in.gcount() != 8) bad(path, 0, "truncated: no compressed sizes after the header");
    h.compressed_bytes = sizes[0];
    h.uncompressed_bytes = sizes[1];
    if (h.compressed_bytes == 0 || h.compressed_bytes > rest - 8)
      bad(path, 0,
          "compressed data of " + std::to_string(h.compressed_bytes) + " bytes, the file holds " +
              std::to_string(rest - 8) + " after the header");
    if (h.uncompressed_bytes != h.points * h.point_step)
      bad(path, 0,
          "compressed data unpacks to " + std::to_string(h.uncompressed_bytes) + " bytes, the header's " +
              std::to_string(h.points) + " points of " + std::to_string(h.point_step) + " bytes need " +
              std::to_string(h.points * h.point_step));
    if (h.uncompressed_bytes > h.compressed_bytes * kMaxCompressionRatio)
      bad(path, 0,
          "compressed data of " + std::to_string(h.compressed_bytes) + " bytes cannot unpack to " +
              std::to_string(h.uncompressed_bytes));
  } else {  // ascii: at least a digit and a separator per value
    std::uint64_t values = 0;
    for (const auto& f : h.fields) values += static_cast<std::uint64_t>(f.count);
    if (h.points > (rest + 1) / (2 * values))
      bad(path, 0,
          "truncated: the header declares " + std::to_string(h.points) + " points of " + std::to_string(values) +
              " values, the file holds only " + std::to_string(rest) + " bytes of text");
  }
  return h;
}

namespace {

/// LZF (the format of PCL's binary_compressed blocks, liblzf's) decoded with every read and
/// write checked against its buffer. Returns false on malformed data.
bool lzf_decode(const std::uint8_t* in, std::size_t in_len, std::uint8_t* out, std::size_t out_len) {
  std::size_t i = 0, o = 0;
  while (i < in_len) {
    const unsigned ctrl = in[i++];
    if (ctrl < 32) {  // a literal run of ctrl + 1 bytes
      const std::size_t n = ctrl + 1;
      if (n > in_len - i || n > out_len - o) return false;
      std::memcpy(out + o, in + i, n);
      i += n;
      o += n;
    } else {  // a back reference: length (ctrl >> 5) + 2, distance from the low 13 bits
      std::size_t n = ctrl >> 5;
      if (n == 7) {
        if (i >= in_len) return false;
        n += in[i++];
      }
      n += 2;
      if (i >= in_len) return false;
      const std::size_t back = ((ctrl & 0x1f) << 8) + in[i++] + 1;
      if (back > o || n > out_len - o) return false;
      for (std::size_t k = 0; k < n; ++k, ++o) out[o] = out[o - back];  // may overlap: byte by byte
    }
  }
  return o == out_len;
}

/// One ascii value into its field's binary form at `dst`.
bool parse_ascii_value(const char* begin, const char* end, const PcdField& f, std::uint8_t* dst) {
  const std::string s(begin, end);
  char* stop = nullptr;
  errno = 0;
  if (f.type == 'F') {
    const double v = std::strtod(s.c_str(), &stop);
    if (stop != s.c_str() + s.size()) return false;
    if (f.size == 4) {
      const float x = static_cast<float>(v);
      std::memcpy(dst, &x, 4);
    } else {
      std::memcpy(dst, &v, 8);
    }
    return true;
  }
  if (f.type == 'U') {
    if (s[0] == '-') return false;
    const unsigned long long v = std::strtoull(s.c_str(), &stop, 10);
    if (errno != 0 || stop != s.c_str() + s.size()) return false;
    if (f.size < 8 && v >> (8 * f.size) != 0) return false;
    std::memcpy(dst, &v, static_cast<std::size_t>(f.size));  // little-endian: the low bytes
    return true;
  }
  const long long v = std::strtoll(s.c_str(), &stop, 10);
  if (errno != 0 || stop != s.c_str() + s.size()) return false;
  if (f.size < 8) {
    const long long lim = 1LL << (8 * f.size - 1);
    if (v < -lim || v >= lim) return false;
  }
  std::memcpy(dst, &v, static_cast<std::size_t>(f.size));
  return true;
}

}  // namespace

std::vector<std::uint8_t> read_pcd_data(const std::string& path, const PcdHeader& h) {
  const std::uint64_t total = h.points * h.point_step;  // checked against the file's size
  std::vector<std::uint8_t> out;
  if (h.points == 0) return out;
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(h.header_bytes));
  auto read = [&](std::vector<std::uint8_t>& buf, std::uint64_t n) {
    buf.resize(static_cast<std::size_t>(n));
    in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(n));
    if (static_cast<std::uint64_t>(in.gcount()) != n) bad(path, 0, "truncated data (the file changed while read?)");
  };
  if (h.data == "binary") {
    read(out, total);
    return out;
  }
  if (h.data == "binary_compressed") {
    std::vector<std::uint8_t> block;
    read(block, 8 + h.compressed_bytes);
    std::vector<std::uint8_t> unpacked(static_cast<std::size_t>(total));
    if (!lzf_decode(block.data() + 8, block.size() - 8, unpacked.data(), unpacked.size()))
      bad(path, 0,
          "the compressed data is malformed (it does not unpack to the " + std::to_string(total) +
              " bytes its header gives)");
    // PCL stores the block field by field (all x, then all y, ...): back to point-major.
    out.resize(unpacked.size());
    std::uint64_t field_begin = 0, offset = 0;
    for (const auto& f : h.fields) {
      const std::uint64_t bytes = static_cast<std::uint64_t>(f.size) * static_cast<std::uint64_t>(f.count);
      for (std::uint64_t p = 0; p < h.points; ++p)
        std::memcpy(&out[p * h.point_step + offset], &unpacked[field_begin + p * bytes], bytes);
      field_begin += bytes * h.points;
      offset += bytes;
    }
    return out;
  }
  // ascii: whitespace-separated values, one point after another (PCL writes a line a point).
  std::vector<std::uint8_t> text;
  read(text, h.file_bytes - h.header_bytes);
  out.resize(static_cast<std::size_t>(total));
  std::size_t pos = 0, line = 1;
  auto next_token = [&](const char*& b, const char*& e) {
    while (pos < text.size() && std::isspace(text[pos])) line += text[pos++] == '\n';
    if (pos == text.size()) return false;
    const std::size_t start = pos;
    while (pos < text.size() && !std::isspace(text[pos])) ++pos;
    b = reinterpret_cast<const char*>(text.data() + start);
    e = reinterpret_cast<const char*>(text.data() + pos);
    return true;
  };
  for (std::uint64_t p = 0; p < h.points; ++p) {
    std::uint64_t offset = 0;
    for (const auto& f : h.fields)
      for (int c = 0; c < f.count; ++c, offset += static_cast<std::uint64_t>(f.size)) {
        const char *b = nullptr, *e = nullptr;
        if (!next_token(b, e))
          bad(path, 0,
              "truncated: the data holds " + std::to_string(p) + " whole points, the header declares " +
                  std::to_string(h.points));
        if (e - b > 64 || !parse_ascii_value(b, e, f, &out[p * h.point_step + offset]))
          bad(path, 0,
              "data line " + std::to_string(line) + ": field '" + f.name + "' expects " +
                  (f.type == 'F'   ? "a number"
                   : f.type == 'U' ? "an unsigned integer"
                                   : "an integer") +
                  " of " + std::to_string(f.size) + " bytes, found '" +
                  std::string(b, std::min<std::ptrdiff_t>(e - b, 40)) + "'");
      }
  }
  return out;
}

}  // namespace graspga
