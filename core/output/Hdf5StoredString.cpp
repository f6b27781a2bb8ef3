#include "core/output/Hdf5StoredString.hpp"

#include <cstring>
#include <fstream>
#include <optional>
#include <utility>
#include <vector>

namespace liqdem {
namespace {

// Message types and datatype class of the HDF5 file format (version-1 object headers).
constexpr std::uint16_t kAttributeMessage = 0x000C;
constexpr std::uint16_t kContinuationMessage = 0x0010;
constexpr unsigned kVariableLengthClass = 9;
// A damaged header's continuations could point at each other; liqdem's headers have a few.
constexpr int kMostHeaderChunks = 64;
// No global heap collection liqdem writes comes near this (it holds the case text and the
// attributes' strings); a larger one is not read into memory to be checked.
constexpr std::uint64_t kLargestCollection = std::uint64_t{256} << 20;

[[noreturn]] void damaged(const std::string& reason) { throw DamagedString(reason + " (a damaged file?)"); }

std::vector<unsigned char> read_bytes(const StoredFileLayout& file, std::uint64_t address,
                                      std::uint64_t count, const char* what) {
  const std::uint64_t offset = file.base + address;
  if (offset < address || offset > file.size || count > file.size - offset)
    damaged(std::string(what) + " at " + std::to_string(address) + " (" + std::to_string(count) +
            " bytes) lies outside the file of " + std::to_string(file.size) + " bytes");
  std::vector<unsigned char> bytes(count);
  std::ifstream in(file.path, std::ios::binary);
  if (!in.seekg(static_cast<std::streamoff>(offset)) ||
      !in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(count)))
    damaged(std::string("cannot read ") + what + " at " + std::to_string(address));
  return bytes;
}

// Little-endian unsigned integer of `width` bytes at bytes[at]; the caller checked the bounds.
std::uint64_t little_endian(const std::vector<unsigned char>& bytes, std::size_t at, unsigned width) {
  std::uint64_t value = 0;
  for (unsigned i = 0; i < width; ++i) value |= std::uint64_t{bytes[at + i]} << (8 * i);
  return value;
}

std::uint64_t aligned8(std::uint64_t n) { return (n + 7) / 8 * 8; }

StoredString decode_element(const std::vector<unsigned char>& bytes, std::size_t at,
                            unsigned address_bytes) {
  return {little_endian(bytes, at, 4), little_endian(bytes, at + 4, address_bytes),
          static_cast<std::uint32_t>(little_endian(bytes, at + 4 + address_bytes, 4))};
}

std::size_t element_bytes(const StoredFileLayout& file) { return 4 + file.address_bytes + 4; }

// The element of attribute message `message` if it is the attribute `name`.
std::optional<StoredString> attribute_element(const StoredFileLayout& file,
                                              const std::vector<unsigned char>& message,
                                              const std::string& name) {
  if (message.size() < 8) damaged("an attribute message of " + std::to_string(message.size()) + " bytes");
  const unsigned version = message[0];
  if (version < 1 || version > 3) damaged("an attribute message of version " + std::to_string(version));
  if (version > 1 && (message[1] & 0x03))
    damaged("an attribute with a shared datatype or dataspace, which liqdem does not write");
  const std::uint64_t name_size = little_endian(message, 2, 2);
  const std::uint64_t type_size = little_endian(message, 4, 2);
  const std::uint64_t space_size = little_endian(message, 6, 2);
  const auto padded = [&](std::uint64_t n) { return version == 1 ? aligned8(n) : n; };
  const std::uint64_t name_at = version == 3 ? 9 : 8;
  const std::uint64_t type_at = name_at + padded(name_size);
  const std::uint64_t data_at = type_at + padded(type_size) + padded(space_size);
  if (data_at > message.size()) damaged("an attribute message shorter than its parts");
  // The stored name ends with its NUL.
  if (name_size != name.size() + 1 ||
      std::memcmp(message.data() + name_at, name.data(), name.size()) != 0)
    return std::nullopt;
  if (type_size < 8 || (message[type_at] & 0x0F) != kVariableLengthClass)
    damaged("the attribute's stored datatype is not a variable-length string");
  if (data_at + element_bytes(file) > message.size())
    damaged("the attribute's stored element is cut short");
  return decode_element(message, data_at, file.address_bytes);
}

}  // namespace

StoredString stored_string_at(const StoredFileLayout& file, std::uint64_t offset) {
  if (offset < file.base) damaged("a string element before the file's first address");
  const auto bytes = read_bytes(file, offset - file.base, element_bytes(file), "the string element");
  return decode_element(bytes, 0, file.address_bytes);
}

StoredString stored_attribute_string(const StoredFileLayout& file, std::uint64_t header,
                                     const std::string& name) {
  // Version-1 prefix: version, reserved, message count (2), reference count (4), size of the
  // first chunk's messages (4), padding to 16 bytes.
  const auto prefix = read_bytes(file, header, 16, "the object header");
  if (prefix[0] != 1)
    damaged("an object header of version " + std::to_string(prefix[0]) + ", which liqdem does not write");
  std::vector<std::pair<std::uint64_t, std::uint64_t>> chunks{{header + 16, little_endian(prefix, 8, 4)}};
  for (std::size_t c = 0; c < chunks.size(); ++c) {
    if (c == kMostHeaderChunks) damaged("an object header of more than 64 chunks");
    const auto chunk = read_bytes(file, chunks[c].first, chunks[c].second, "an object header chunk");
    // Each message: type (2), size (2), flags (1), reserved (3), then its data.
    for (std::size_t at = 0; at + 8 <= chunk.size();) {
      const auto type = little_endian(chunk, at, 2);
      const auto size = little_endian(chunk, at + 2, 2);
      if (size > chunk.size() - at - 8) damaged("an object header message overruns its chunk");
      const std::vector<unsigned char> data(chunk.begin() + static_cast<std::ptrdiff_t>(at + 8),
                                            chunk.begin() + static_cast<std::ptrdiff_t>(at + 8 + size));
      if (type == kContinuationMessage) {
        if (size < file.address_bytes + file.length_bytes) damaged("a continuation message cut short");
        chunks.emplace_back(little_endian(data, 0, file.address_bytes),
                            little_endian(data, file.address_bytes, file.length_bytes));
      } else if (type == kAttributeMessage) {
        if (const auto element = attribute_element(file, data, name)) return *element;
      }
      at += 8 + size;
    }
  }
  damaged("the attribute '" + name + "' is not in its object header's messages");
}

void check_stored_string(const StoredFileLayout& file, const StoredString& element) {
  if (element.length > file.size)
    damaged("the string's stored length of " + std::to_string(element.length) +
            " bytes exceeds the file's " + std::to_string(file.size));
  // Collection: "GCOL", version 1, reserved (3), its size; then objects, each: index (2),
  // reference count (2), reserved (4), size, data padded to 8 bytes. Index 0 is the free space,
  // whose size includes its own header. This walk is libhdf5's (H5HG__cache_heap_deserialize).
  const std::size_t header = 8 + file.length_bytes;
  const auto prefix = read_bytes(file, element.collection, header, "the global heap collection");
  if (std::memcmp(prefix.data(), "GCOL", 4) != 0 || prefix[4] != 1)
    damaged("no global heap collection of version 1 at " + std::to_string(element.collection));
  const std::uint64_t size = little_endian(prefix, 8, file.length_bytes);
  if (size < header || size > kLargestCollection)
    damaged("a global heap collection of " + std::to_string(size) + " bytes");
  const auto heap = read_bytes(file, element.collection, size, "the global heap collection");
  const std::size_t object_header = 8 + file.length_bytes;
  std::optional<std::uint64_t> object_size;
  for (std::uint64_t at = header; at < size;) {
    if (at + object_header > size) break;  // too small for an object: free space
    const auto index = little_endian(heap, at, 2);
    const auto stored = little_endian(heap, at + 8, file.length_bytes);
    if (stored > size) damaged("a global heap object larger than its collection");
    const std::uint64_t need = index > 0 ? object_header + aligned8(stored) : stored;
    if (need == 0 || need > size - at)
      damaged("a global heap object of " + std::to_string(stored) + " bytes at " +
              std::to_string(at) + " that " + (need == 0 ? "is empty" : "overruns its collection"));
    if (index == element.index) object_size = stored;
    at += need;
  }
  if (element.index == 0 || !object_size)
    damaged("the string's global heap object " + std::to_string(element.index) +
            " is not in its collection");
  if (*object_size != element.length)
    damaged("the string's stored length of " + std::to_string(element.length) +
            " bytes does not match its global heap object of " + std::to_string(*object_size));
}

}  // namespace liqdem
