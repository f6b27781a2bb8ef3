#include "core/output/XdmfWriter.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "core/output/Hdf5File.hpp"
#include "core/output/ResultWriter.hpp"
#include "tests/output/ScratchDir.hpp"

namespace liqdem {
namespace {

using test::ScratchDir;

// A strict reader for the XML subset XDMF uses (declaration, elements, quoted attributes, text,
// the five predefined entities). Throws on anything not well formed, so a parse is the check.
struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;
  std::vector<std::unique_ptr<XmlElement>> children;

  std::vector<const XmlElement*> all(const std::string& tag) const {
    std::vector<const XmlElement*> found;
    if (name == tag) found.push_back(this);
    for (const auto& c : children) {
      const auto below = c->all(tag);
      found.insert(found.end(), below.begin(), below.end());
    }
    return found;
  }
};

class XmlReader {
 public:
  explicit XmlReader(std::string text) : s_(std::move(text)) {}

  std::unique_ptr<XmlElement> document() {
    skip_space();
    if (s_.compare(i_, 5, "<?xml") == 0) {
      const auto end = s_.find("?>", i_);
      if (end == std::string::npos) fail("unterminated declaration");
      i_ = end + 2;
    }
    skip_space();
    auto root = element();
    skip_space();
    if (i_ != s_.size()) fail("content after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("XML not well formed at offset " + std::to_string(i_) + ": " + why);
  }
  void skip_space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  void expect(char c) {
    if (i_ >= s_.size() || s_[i_] != c) fail(std::string("expected '") + c + "'");
    ++i_;
  }
  std::string name() {
    const auto start = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_' ||
                              s_[i_] == ':' || s_[i_] == '-' || s_[i_] == '.'))
      ++i_;
    if (i_ == start) fail("expected a name");
    return s_.substr(start, i_ - start);
  }
  std::string decoded(const std::string& raw) const {
    static const std::map<std::string, char> entities{
        {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
    std::string out;
    for (std::size_t k = 0; k < raw.size(); ++k) {
      if (raw[k] == '<') fail("'<' in text");
      if (raw[k] != '&') {
        out += raw[k];
        continue;
      }
      const auto end = raw.find(';', k);
      const auto found = end == std::string::npos ? entities.end() : entities.find(raw.substr(k + 1, end - k - 1));
      if (found == entities.end()) fail("unknown entity");
      out += found->second;
      k = end;
    }
    return out;
  }
  std::unique_ptr<XmlElement> element() {
    expect('<');
    auto e = std::make_unique<XmlElement>();
    e->name = name();
    for (;;) {
      skip_space();
      if (i_ < s_.size() && (s_[i_] == '/' || s_[i_] == '>')) break;
      const std::string key = name();
      skip_space();
      expect('=');
      skip_space();
      if (i_ >= s_.size() || (s_[i_] != '"' && s_[i_] != '\'')) fail("unquoted attribute");
      const char quote = s_[i_++];
      const auto end = s_.find(quote, i_);
      if (end == std::string::npos) fail("unterminated attribute");
      if (!e->attributes.emplace(key, decoded(s_.substr(i_, end - i_))).second)
        fail("repeated attribute " + key);
      i_ = end + 1;
    }
    if (s_[i_] == '/') {
      ++i_;
      expect('>');
      return e;
    }
    expect('>');
    for (;;) {
      const auto next = s_.find('<', i_);
      if (next == std::string::npos) fail("unclosed <" + e->name + ">");
      e->text += decoded(s_.substr(i_, next - i_));
      i_ = next;
      if (s_.compare(i_, 2, "</") == 0) {
        i_ += 2;
        if (name() != e->name) fail("mismatched closing tag for <" + e->name + ">");
        skip_space();
        expect('>');
        return e;
      }
      e->children.push_back(element());
    }
  }

  std::string s_;
  std::size_t i_ = 0;
};

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \n\t");
  return first == std::string::npos ? "" : text.substr(first, text.find_last_not_of(" \n\t") - first + 1);
}

TEST(XmlReader, RefusesMalformedXml) {  // the checker itself must be able to fail
  EXPECT_THROW(XmlReader("<a><b></a></b>").document(), std::runtime_error);
  EXPECT_THROW(XmlReader("<a x=1/>").document(), std::runtime_error);
  EXPECT_THROW(XmlReader("<a>&bogus;</a>").document(), std::runtime_error);
  EXPECT_THROW(XmlReader("<a/><b/>").document(), std::runtime_error);
  EXPECT_NO_THROW(XmlReader("<?xml version=\"1.0\"?>\n<a x='1'><b>&amp;</b></a>\n").document());
}

TEST(Xdmf, SnapshotIndexIsWellFormedAndPointsAtExistingDatasets) {
  ScratchDir dir;
  const auto h5 = dir / "run & co.h5";  // a name that must be escaped in the XML
  ParticleArrays particles;
  for (int i = 0; i < 6; ++i) particles.add(Vec3(1e-3 * i, 0.0, 0.0), 1e-3, 2650.0);
  const std::vector<double> times{0.0, 0.1 / 3.0, 0.25};
  {
    ResultWriter out(h5);
    out.write_snapshot(times[0], particles);
    out.write_snapshot(times[1], particles, std::vector<std::size_t>{1, 3});
    out.write_snapshot(times[2], particles);
    out.close();
  }
  const auto xmf = XdmfWriter::beside(h5);
  ASSERT_TRUE(std::filesystem::exists(xmf));
  std::stringstream text;
  text << std::ifstream(xmf).rdbuf();
  const auto root = XmlReader(text.str()).document();
  EXPECT_EQ(root->name, "Xdmf");
  const auto grids = root->all("Grid");
  ASSERT_EQ(grids.size(), 4u);  // the temporal collection and one grid per snapshot
  EXPECT_EQ(grids[0]->attributes.at("CollectionType"), "Temporal");

  const Hdf5File file(h5, Hdf5File::Access::ReadOnly);
  std::size_t references = 0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const XmlElement& grid = *grids[k + 1];
    const auto time = grid.all("Time");
    ASSERT_EQ(time.size(), 1u);
    EXPECT_EQ(std::stod(time[0]->attributes.at("Value")), times[k]);  // shortest exact text
    const std::size_t count = k == 1 ? 2 : 6;
    EXPECT_EQ(grid.all("Topology")[0]->attributes.at("NumberOfElements"), std::to_string(count));
    EXPECT_EQ(grid.all("Topology")[0]->attributes.at("TopologyType"), "Polyvertex");
    for (const XmlElement* item : grid.all("DataItem")) {
      const std::string reference = trimmed(item->text);
      const auto colon = reference.find(':');
      ASSERT_NE(colon, std::string::npos) << reference;
      EXPECT_EQ(reference.substr(0, colon), h5.filename().string());  // beside the .xmf
      const std::string dataset = reference.substr(colon + 1);
      ASSERT_TRUE(file.exists(dataset)) << dataset;
      std::string dims;
      for (const auto d : file.dims(dataset)) {
        if (!dims.empty()) dims += ' ';
        dims += std::to_string(d);
      }
      EXPECT_EQ(item->attributes.at("Dimensions"), dims) << dataset;
      const std::string type = item->attributes.at("NumberType") + item->attributes.at("Precision");
      const bool matches = (type == "Float8" && file.holds<double>(dataset)) ||
                           (type == "Int4" && file.holds<std::int32_t>(dataset)) ||
                           (type == "UChar1" && file.holds<std::uint8_t>(dataset));
      EXPECT_TRUE(matches) << dataset << " declared " << type;
      ++references;
    }
  }
  EXPECT_EQ(references, 5u + 6u + 5u);  // position + 4 attributes, and index in the selection
}

// An independent well-formedness check by libxml2's xmllint, where it is installed.
TEST(Xdmf, XmllintAcceptsTheIndex) {
  if (std::system("command -v xmllint > /dev/null 2>&1") != 0) GTEST_SKIP() << "xmllint not installed";
  ScratchDir dir;
  XdmfWriter index(dir / "a.xmf", "a<b>.h5");
  index.add({"/snapshots/000000", 1e-3, 10, false});
  index.add({"/snapshots/000001", 2e-3, 4, true});
  index.write();
  EXPECT_EQ(std::system(("xmllint --noout '" + (dir / "a.xmf").string() + "'").c_str()), 0);
}

}  // namespace
}  // namespace liqdem
