#include "core/output/Hdf5Superblock.hpp"

#include <array>
#include <fstream>

namespace liqdem {

namespace {

constexpr std::uint32_t rotate(std::uint32_t x, int k) { return (x << k) | (x >> (32 - k)); }

void mix(std::uint32_t& a, std::uint32_t& b, std::uint32_t& c) {
  a -= c; a ^= rotate(c, 4);  c += b;
  b -= a; b ^= rotate(a, 6);  a += c;
  c -= b; c ^= rotate(b, 8);  b += a;
  a -= c; a ^= rotate(c, 16); c += b;
  b -= a; b ^= rotate(a, 19); a += c;
  c -= b; c ^= rotate(b, 4);  b += a;
}

void final_mix(std::uint32_t& a, std::uint32_t& b, std::uint32_t& c) {
  c ^= b; c -= rotate(b, 14);
  a ^= c; a -= rotate(c, 11);
  b ^= a; b -= rotate(a, 25);
  c ^= b; c -= rotate(b, 16);
  a ^= c; a -= rotate(c, 4);
  b ^= a; b -= rotate(a, 14);
  c ^= b; c -= rotate(b, 24);
}

std::uint64_t little_endian(const unsigned char* bytes, int count) {
  std::uint64_t value = 0;
  for (int i = count - 1; i >= 0; --i) value = value << 8 | bytes[i];
  return value;
}

// The superblock of versions 2 and 3 (HDF5 file format specification, II.A): signature (8),
// version, widths of offsets and lengths, consistency flags, then the base, extension, end-of-file
// and root addresses (8 bytes each in liqdem's files) and the checksum of all before it.
constexpr std::array<unsigned char, 8> kSignature{0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
constexpr std::size_t kSuperblockBytes = 48;
constexpr unsigned kVersionWritten = 3;
constexpr unsigned char kOpenForWriting = 0x01, kOpenForSwmrWriting = 0x04;

}  // namespace

std::uint32_t hdf5_metadata_checksum(std::span<const unsigned char> bytes) {
  std::size_t length = bytes.size();
  const unsigned char* k = bytes.data();
  std::uint32_t a = 0xdeadbeef + static_cast<std::uint32_t>(length);
  std::uint32_t b = a, c = a;
  for (; length > 12; length -= 12, k += 12) {
    a += static_cast<std::uint32_t>(little_endian(k, 4));
    b += static_cast<std::uint32_t>(little_endian(k + 4, 4));
    c += static_cast<std::uint32_t>(little_endian(k + 8, 4));
    mix(a, b, c);
  }
  if (length == 0) return c;
  std::array<unsigned char, 12> tail{};
  std::copy(k, k + length, tail.begin());
  a += static_cast<std::uint32_t>(little_endian(tail.data(), 4));
  b += static_cast<std::uint32_t>(little_endian(tail.data() + 4, 4));
  c += static_cast<std::uint32_t>(little_endian(tail.data() + 8, 4));
  final_mix(a, b, c);
  return c;
}

std::optional<std::string> superblock_refusal(const std::filesystem::path& path, bool written_here) {
  std::error_code error;
  const auto size = std::filesystem::file_size(path, error);
  if (error) return "cannot read its size: " + error.message();
  std::array<unsigned char, kSuperblockBytes> bytes{};
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(bytes.data()), bytes.size());
  const auto read = static_cast<std::size_t>(in.gcount());
  if (read < 9 || !std::equal(kSignature.begin(), kSignature.end(), bytes.begin()))
    return std::string("not an HDF5 file liqdem wrote: no HDF5 signature at its start");
  const unsigned version = bytes[8];
  if (version < 2)
    return "its HDF5 superblock is version " + std::to_string(version) +
           ", the format without metadata checksums that liqdem wrote until 21 December 2026 "
           "(or a damaged version byte); liqdem reads only the checksummed format it writes now "
           "(version 3), since libhdf5 misreads damaged unchecked files: run the case again to "
           "rewrite it (docs/results.md)";
  if (version > kVersionWritten)
    return "its HDF5 superblock is version " + std::to_string(version) +
           ", newer than the version 3 liqdem writes and this libhdf5 reads";
  if (read < kSuperblockBytes || size < kSuperblockBytes)
    return "truncated: the file has " + std::to_string(size) + " bytes, less than its superblock";
  const auto stored = static_cast<std::uint32_t>(little_endian(&bytes[44], 4));
  if (hdf5_metadata_checksum(std::span(bytes).first(44)) != stored)
    return std::string("damaged: its superblock's checksum does not match its bytes");
  if (version != kVersionWritten)
    return "its HDF5 superblock is version 2 (the HDF5 1.8 format, whose chunk indexes carry no "
           "checksums), not the version 3 liqdem writes";
  if (bytes[9] != 8 || bytes[10] != 8)
    return "its addresses and lengths are " + std::to_string(bytes[9]) + " and " +
           std::to_string(bytes[10]) + " bytes wide, where liqdem writes 8 and 8";
  if (written_here) return std::nullopt;
  if (bytes[11] & (kOpenForWriting | kOpenForSwmrWriting))
    return std::string(
        "its writer has not closed it: a run still writing it, or one that was interrupted "
        "(a result is complete only once its run ends; 'h5clear -s' clears the mark of an "
        "interrupted one, whose last flushed state it then reads)");
  const std::uint64_t base = little_endian(&bytes[12], 8), end = little_endian(&bytes[28], 8);
  if (base != 0) return std::string("it has a user block, which liqdem does not write");
  if (size < end)
    return "truncated: the file has " + std::to_string(size) + " bytes, its superblock records " +
           std::to_string(end) + " (an interrupted copy or write?)";
  return std::nullopt;
}

}  // namespace liqdem
