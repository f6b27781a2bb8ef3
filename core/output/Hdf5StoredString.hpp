#pragma once
// Checks a variable-length string's stored bytes against the file before libhdf5 reads it.
// libhdf5 1.10 trusts them: it allocates (and clears) a buffer of the element's stored length,
// loops forever on a global heap collection whose free-space object has size 0, and copies a heap
// object of any size into that buffer. These checks read the same bytes from the file and refuse
// what would make libhdf5 do so, throwing DamagedString with the reason. They cover what liqdem
// writes (version-1 object headers, global heap collections of version 1); anything else is
// refused too, as a file liqdem did not write.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace liqdem {

struct DamagedString : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The facts of one file the checks need: its size, where HDF5 addresses start (the user block),
// and the widths of addresses and lengths (the superblock's, 8 and 8 in liqdem's files).
struct StoredFileLayout {
  std::filesystem::path path;
  std::uint64_t size = 0;
  std::uint64_t base = 0;
  unsigned address_bytes = 8;
  unsigned length_bytes = 8;
};

// One stored variable-length element: its length, and the global heap object holding its bytes.
struct StoredString {
  std::uint64_t length = 0;
  std::uint64_t collection = 0;  // HDF5 address of the global heap collection
  std::uint32_t index = 0;       // object index in that collection
};

// The element at a file offset (a contiguous dataset's raw data, H5Dget_offset).
StoredString stored_string_at(const StoredFileLayout& file, std::uint64_t offset);

// The element of the scalar attribute `name` in the version-1 object header at HDF5 address
// `header` (its prefix, messages and continuation chunks).
StoredString stored_attribute_string(const StoredFileLayout& file, std::uint64_t header,
                                     const std::string& name);

// Refuses an element whose global heap collection lies outside the file, is malformed (an object
// that does not advance or overruns the collection), lacks the object, or whose object's size is
// not the element's length.
void check_stored_string(const StoredFileLayout& file, const StoredString& element);

}  // namespace liqdem
