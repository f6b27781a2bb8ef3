#pragma once
// An XDMF 3 index of a result's particle snapshots so ParaView (Xdmf3 reader) opens them: a
// temporal collection of Polyvertex grids whose geometry and attributes point into the .h5.
#include <filesystem>
#include <string>
#include <vector>

namespace liqdem {

struct XdmfSnapshot {
  std::string group;      // e.g. "/snapshots/000003"
  double time = 0.0;      // s
  std::size_t count = 0;  // particles in the snapshot
  bool has_index = false; // a selection snapshot also carries "index"
};

class XdmfWriter {
 public:
  // h5_reference: how the .xmf names the .h5, normally its bare file name (both side by side).
  XdmfWriter(std::filesystem::path xmf_path, std::string h5_reference);

  // result.h5 -> result.xmf
  static std::filesystem::path beside(const std::filesystem::path& h5_file);

  void add(const XdmfSnapshot& snapshot);
  std::string xml() const;
  void write() const;  // whole file, replaced atomically (written beside, then renamed)

 private:
  std::filesystem::path xmf_path_;
  std::string h5_reference_;
  std::vector<XdmfSnapshot> snapshots_;
};

}  // namespace liqdem
