// particle_xdmf: the XDMF index ParaView opens names every snapshot file with its time, the
// position dataset and each attribute with its rank and number type, and is well-formed XML.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <string>
#include <vector>

#include "core/xdmf.h"

using namespace airgrain;

namespace {
// Checks that tags nest and close, attribute values are quoted, and returns the element names in
// document order (empty on any error, with `error` set).
std::vector<std::string> elements(const std::string& x, std::string& error) {
  std::vector<std::string> stack, order;
  std::size_t i = 0;
  auto fail = [&](const std::string& why) {
    error = why + " at offset " + std::to_string(i);
    return std::vector<std::string>{};
  };
  while ((i = x.find('<', i)) != std::string::npos) {
    if (x.compare(i, 2, "<?") == 0) {
      const std::size_t e = x.find("?>", i);
      if (e == std::string::npos) return fail("unclosed declaration");
      i = e + 2;
      continue;
    }
    const bool closing = x.compare(i, 2, "</") == 0;
    std::size_t j = i + (closing ? 2 : 1);
    std::size_t k = j;
    while (k < x.size() && (std::isalnum(static_cast<unsigned char>(x[k])) || x[k] == '_')) ++k;
    const std::string name = x.substr(j, k - j);
    if (name.empty()) return fail("tag without a name");
    bool in_quote = false, self_closing = false;
    for (; k < x.size(); ++k) {
      if (x[k] == '"') in_quote = !in_quote;
      else if (!in_quote && x[k] == '<') return fail("'<' inside a tag");
      else if (!in_quote && x[k] == '>') break;
    }
    if (k == x.size()) return fail("unterminated tag");
    self_closing = x[k - 1] == '/';
    if (closing) {
      if (stack.empty() || stack.back() != name) return fail("mismatched </" + name + ">");
      stack.pop_back();
    } else {
      order.push_back(name);
      if (!self_closing) stack.push_back(name);
    }
    i = k + 1;
  }
  if (!stack.empty()) return fail("unclosed <" + stack.back() + ">");
  return order;
}

std::size_t count(const std::string& s, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t p = s.find(part); p != std::string::npos; p = s.find(part, p + 1)) ++n;
  return n;
}
} // namespace

TEST(Xdmf, CheckerRejectsBrokenXml) {
  // The well-formedness check must itself be able to fail.
  std::string err;
  EXPECT_TRUE(elements("<a><b></a></b>", err).empty());
  EXPECT_FALSE(err.empty());
  err.clear();
  EXPECT_TRUE(elements("<a><b/>", err).empty());
  EXPECT_FALSE(err.empty());
  err.clear();
  EXPECT_EQ(elements("<?xml?><a x=\"1>2\"><b/></a>", err).size(), 2u) << err;
}

TEST(Xdmf, NamesEverySnapshotTimeAndAttribute) {
  const std::vector<XdmfSnapshot> snaps{{0.0, "snapshots/particles_000000.h5", 5},
                                        {0.0125, "snapshots/particles_000001.h5", 5},
                                        {1.5e-7, "snapshots/particles_000002.h5", 1234567}};
  const std::vector<XdmfAttribute> attrs{{"id", 1, "Int"}, {"radius", 1}, {"velocity", 3}};
  const std::string x = particle_xdmf(snaps, attrs);

  std::string err;
  const auto order = elements(x, err);
  ASSERT_FALSE(order.empty()) << err << "\n" << x;
  EXPECT_EQ(order.front(), "Xdmf");
  EXPECT_EQ(count(x, "CollectionType=\"Temporal\""), 1u);
  EXPECT_EQ(count(x, "<Time "), 3u);
  EXPECT_EQ(count(x, "<Attribute "), 9u);

  // Each snapshot's block names its time, its particle count and its file for every dataset.
  std::size_t begin = 0;
  for (std::size_t s = 0; s < snaps.size(); ++s, ++begin) {
    begin = x.find("<Grid Name=\"grains\"", begin);
    ASSERT_NE(begin, std::string::npos);
    const std::size_t end = x.find("</Grid>", begin);
    const std::string block = x.substr(begin, end - begin);
    char t[64];
    std::snprintf(t, sizeof t, "<Time Value=\"%.10g\"/>", snaps[s].time);
    EXPECT_NE(block.find(t), std::string::npos) << t << "\n" << block;
    const std::string n = std::to_string(snaps[s].n_particles);
    EXPECT_NE(block.find("NumberOfElements=\"" + n + "\""), std::string::npos) << block;
    EXPECT_NE(block.find(snaps[s].h5_file + ":/position"), std::string::npos) << block;
    EXPECT_NE(block.find("Dimensions=\"" + n + " 3\""), std::string::npos) << block;
    for (const auto& a : attrs) {
      EXPECT_NE(block.find("Name=\"" + a.name + "\""), std::string::npos) << a.name;
      EXPECT_NE(block.find(snaps[s].h5_file + ":/" + a.name), std::string::npos) << a.name;
    }
    EXPECT_EQ(count(block, "h5:/"), 1u + attrs.size()) << "no other snapshot's file in this block";
  }
  EXPECT_NE(x.find("Name=\"velocity\" AttributeType=\"Vector\""), std::string::npos);
  EXPECT_NE(x.find("Name=\"radius\" AttributeType=\"Scalar\""), std::string::npos);
  EXPECT_NE(x.find("NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">snapshots/particles_000000.h5:/id"),
            std::string::npos);
  EXPECT_NE(x.find("Dimensions=\"1234567\" NumberType=\"Float\""), std::string::npos)
      << "a scalar attribute is a list of N values";
}

TEST(Xdmf, NoSnapshotsIsStillAValidDocument) {
  std::string err;
  const auto order = elements(particle_xdmf({}, {{"radius", 1}}), err);
  EXPECT_EQ(order, (std::vector<std::string>{"Xdmf", "Domain", "Grid"})) << err;
}
