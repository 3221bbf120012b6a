#include "sweep/cache/record_codec.h"

#include <array>
#include <stdexcept>

namespace platoon {

namespace {

void put_varint(std::string& out, std::uint64_t x) {
  while (x >= 0x80) {
    out.push_back(static_cast<char>((x & 0x7f) | 0x80));
    x >>= 7;
  }
  out.push_back(static_cast<char>(x));
}

std::uint64_t get_varint(const std::string& in, std::size_t& pos) {
  std::uint64_t x = 0;
  for (int shift = 0; shift < 64; shift += 7) {
    if (pos >= in.size()) throw std::invalid_argument("sample records: truncated varint");
    const auto byte = static_cast<unsigned char>(in[pos++]);
    const std::uint64_t bits = byte & 0x7f;
    if (shift == 63 && bits > 1) throw std::invalid_argument("sample records: varint overflows");
    x |= bits << shift;
    if ((byte & 0x80) == 0) {
      if (byte == 0 && shift > 0) throw std::invalid_argument("sample records: overlong varint");
      return x;
    }
  }
  throw std::invalid_argument("sample records: varint longer than 10 bytes");
}

std::uint64_t zigzag(std::int64_t x) {
  return (static_cast<std::uint64_t>(x) << 1) ^ static_cast<std::uint64_t>(x >> 63);
}

std::int64_t unzigzag(std::uint64_t u) {
  return static_cast<std::int64_t>(u >> 1) ^ -static_cast<std::int64_t>(u & 1);
}

constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

}  // namespace

std::string pack_sample_records(const std::vector<SampleRecord>& records) {
  std::string out;
  out.reserve(records.size() * 2);
  for (const SampleRecord& r : records) {
    if (r.collisions < 0) throw std::invalid_argument("sample records: negative collision count");
    if (r.collisions == 0 && r.severity_units != 0)
      throw std::invalid_argument("sample records: a severity without a collision");
    put_varint(out, static_cast<std::uint64_t>(r.collisions));
    if (r.collisions > 0) put_varint(out, zigzag(r.severity_units));
  }
  return out;
}

std::vector<SampleRecord> unpack_sample_records(const std::string& bytes, std::size_t count) {
  if (count > bytes.size())  // every record takes at least one byte
    throw std::invalid_argument("sample records: fewer bytes than samples");
  std::vector<SampleRecord> out;
  out.reserve(count);
  std::size_t pos = 0;
  while (out.size() < count) {
    const std::uint64_t n = get_varint(bytes, pos);
    if (n > static_cast<std::uint64_t>(INT32_MAX))
      throw std::invalid_argument("sample records: collision count out of range");
    SampleRecord r;
    r.collisions = static_cast<std::int32_t>(n);
    if (n > 0) r.severity_units = unzigzag(get_varint(bytes, pos));
    out.push_back(r);
  }
  if (pos != bytes.size())
    throw std::invalid_argument("sample records: more bytes than the sample count needs");
  return out;
}

std::string base64_encode(const std::string& bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = static_cast<unsigned char>(bytes[i]) << 16 |
                            static_cast<unsigned char>(bytes[i + 1]) << 8 |
                            static_cast<unsigned char>(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out.push_back(kAlphabet[(v >> s) & 63]);
  }
  const std::size_t rest = bytes.size() - i;
  if (rest > 0) {
    std::uint32_t v = static_cast<unsigned char>(bytes[i]) << 16;
    if (rest == 2) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(rest == 2 ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

std::string base64_decode(const std::string& text) {
  static const std::array<int, 256> value = [] {
    std::array<int, 256> v{};
    v.fill(-1);
    for (int k = 0; k < 64; ++k) v[static_cast<unsigned char>(kAlphabet[k])] = k;
    return v;
  }();
  if (text.size() % 4 != 0) throw std::invalid_argument("base64: length not a multiple of 4");
  std::string out;
  out.reserve(text.size() / 4 * 3);
  for (std::size_t i = 0; i < text.size(); i += 4) {
    const bool last = i + 4 == text.size();
    int pad = 0;
    if (last && text[i + 3] == '=') pad = text[i + 2] == '=' ? 2 : 1;
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = text[i + k];
      int d = 0;
      if (k >= 4 - pad) {
        if (c != '=') throw std::invalid_argument("base64: bad padding");
      } else {
        d = value[static_cast<unsigned char>(c)];
        if (d < 0) throw std::invalid_argument("base64: a character outside the alphabet");
      }
      v = v << 6 | static_cast<std::uint32_t>(d);
    }
    // Canonical only: the bits under the padding must be zero, so each byte string has one text.
    if ((pad == 1 && (v & 0xff) != 0) || (pad == 2 && (v & 0xffff) != 0))
      throw std::invalid_argument("base64: non-zero bits under the padding");
    out.push_back(static_cast<char>(v >> 16));
    if (pad < 2) out.push_back(static_cast<char>((v >> 8) & 0xff));
    if (pad < 1) out.push_back(static_cast<char>(v & 0xff));
  }
  return out;
}

std::string encode_sample_records(const std::vector<SampleRecord>& records) {
  return base64_encode(pack_sample_records(records));
}

std::vector<SampleRecord> decode_sample_records(const std::string& text, std::size_t count) {
  return unpack_sample_records(base64_decode(text), count);
}

}  // namespace platoon
