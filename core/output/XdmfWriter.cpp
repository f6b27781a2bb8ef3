#include "core/output/XdmfWriter.hpp"

#include <charconv>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace liqdem {
namespace {

std::string escape_xml(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

// Shortest text that reads back to the same double.
std::string exact(double value) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  return {text, end};
}

struct Field {
  const char* name;
  const char* attribute_type;  // XDMF AttributeType; nullptr for the geometry
  const char* number_type;
  int precision;
  int components;
};

// The snapshot datasets ResultWriter writes (docs/results.md).
constexpr Field position{"position", nullptr, "Float", 8, 3};
constexpr Field attributes[] = {
    {"radius", "Scalar", "Float", 8, 1},
    {"velocity", "Vector", "Float", 8, 3},
    {"angular_velocity", "Vector", "Float", 8, 3},
    {"type", "Scalar", "UChar", 1, 1},
};
constexpr Field index{"index", "Scalar", "Int", 4, 1};

}  // namespace

XdmfWriter::XdmfWriter(std::filesystem::path xmf_path, std::string h5_reference)
    : xmf_path_(std::move(xmf_path)), h5_reference_(std::move(h5_reference)) {}

std::filesystem::path XdmfWriter::beside(const std::filesystem::path& h5_file) {
  auto xmf = h5_file;
  return xmf.replace_extension(".xmf");
}

void XdmfWriter::add(const XdmfSnapshot& snapshot) { snapshots_.push_back(snapshot); }

std::string XdmfWriter::xml() const {
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<Xdmf Version=\"3.0\">\n"
      "  <Domain>\n"
      "    <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& s : snapshots_) {
    const std::string n = std::to_string(s.count);
    const auto data_item = [&](const Field& f) {
      const std::string dims = f.components == 1 ? n : n + " " + std::to_string(f.components);
      return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + f.number_type +
             "\" Precision=\"" + std::to_string(f.precision) + "\" Format=\"HDF\">" +
             escape_xml(h5_reference_ + ":" + s.group + "/" + f.name) + "</DataItem>";
    };
    const auto attribute = [&](const Field& f) {
      return "        <Attribute Name=\"" + std::string(f.name) + "\" AttributeType=\"" +
             f.attribute_type + "\" Center=\"Node\">\n          " + data_item(f) +
             "\n        </Attribute>\n";
    };
    const std::string name = "snapshot_" + s.group.substr(s.group.find_last_of('/') + 1);
    out += "      <Grid Name=\"" + escape_xml(name) + "\" GridType=\"Uniform\">\n";
    out += "        <Time Value=\"" + exact(s.time) + "\"/>\n";
    out += "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + n + "\"/>\n";
    out += "        <Geometry GeometryType=\"XYZ\">\n          " + data_item(position) +
           "\n        </Geometry>\n";
    for (const auto& f : attributes) out += attribute(f);
    if (s.has_index) out += attribute(index);
    out += "      </Grid>\n";
  }
  out += "    </Grid>\n  </Domain>\n</Xdmf>\n";
  return out;
}

void XdmfWriter::write() const {
  auto partial = xmf_path_;
  partial += ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    out << xml();
    if (!out.flush()) throw std::runtime_error("XDMF: cannot write '" + partial.string() + "'");
  }
  std::error_code error;
  std::filesystem::rename(partial, xmf_path_, error);
  if (error)
    throw std::runtime_error("XDMF: cannot rename '" + partial.string() + "' to '" +
                             xmf_path_.string() + "': " + error.message());
}

}  // namespace liqdem
