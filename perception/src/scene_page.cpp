#include "graspga/perception/scene_page.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <set>
#include <string_view>

#include "scene_page_assets.hpp"

namespace graspga {
namespace {

using nlohmann::json;

/// RFC 4648 base64 of raw bytes: the page decodes it into typed arrays.
std::string base64(const void* data, std::size_t n) {
  static const char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* b = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  for (std::size_t i = 0; i < n; i += 3) {
    const unsigned v = (b[i] << 16) | (i + 1 < n ? b[i + 1] << 8 : 0) | (i + 2 < n ? b[i + 2] : 0);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < n ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < n ? kAlphabet[v & 63] : '=';
  }
  return out;
}

std::string positions(const std::vector<Eigen::Vector3f>& p) {
  std::vector<float> xyz;
  xyz.reserve(3 * p.size());
  for (const auto& v : p) xyz.insert(xyz.end(), {v.x(), v.y(), v.z()});
  return base64(xyz.data(), xyz.size() * sizeof(float));
}

std::string colours(const std::vector<Rgb8>& c) { return base64(c.data(), c.size() * sizeof(Rgb8)); }

json rgb(const Rgb8& c) { return json::array({c[0], c[1], c[2]}); }

json facts_json(const PageFacts& facts) {
  json a = json::array();
  for (const auto& [k, v] : facts) a.push_back(json::array({k, v}));
  return a;
}

json mesh_json(const PageMesh& m) {
  std::vector<std::uint32_t> idx;
  idx.reserve(3 * m.mesh_C.triangles.size());
  for (const auto& t : m.mesh_C.triangles)
    for (int k : t) idx.push_back(static_cast<std::uint32_t>(k));
  json j = {{"layer", m.layer},
            {"positions", positions(m.mesh_C.vertices)},
            {"indices", base64(idx.data(), idx.size() * sizeof(std::uint32_t))},
            {"color", rgb(m.color)},
            {"opacity", m.opacity},
            {"flat", m.flat}};
  if (m.mesh_C.vertex_colors.size() == m.mesh_C.vertices.size() && !m.mesh_C.vertices.empty())
    j["colors"] = colours(m.mesh_C.vertex_colors);
  return j;
}

json lines_json(const PageLines& l) {
  return {{"layer", l.layer}, {"positions", positions(l.segments_C)}, {"color", rgb(l.color)}};
}

json points_json(const PagePoints& p) {
  std::vector<Rgb8> c = p.colors;
  c.resize(p.points_C.size(), Rgb8{150, 150, 150});
  return {{"layer", p.layer}, {"positions", positions(p.points_C)}, {"colors", colours(c)}, {"size_m", p.size_m}};
}

json matrix_column_major(const Eigen::Isometry3f& X) {
  json m = json::array();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m.push_back(X.matrix()(r, c));
  return m;
}

/// `tmpl` with each marker (each present once) replaced by its text. The markers are found
/// in the template alone, so a marker that appears inside an inserted text stays as it is.
/// The texts are not copied, and the page is allocated once: its 2.7 MB would otherwise be
/// copied and grown a few times, each new block paid in page faults.
std::string fill(std::string_view tmpl, const std::vector<std::pair<std::string_view, std::string_view>>& parts) {
  std::vector<std::pair<std::size_t, std::size_t>> at;  // (position in tmpl, index in parts)
  std::size_t size = tmpl.size();
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const auto pos = tmpl.find(parts[k].first);
    if (pos == std::string_view::npos)
      throw std::logic_error("scene page template lacks " + std::string(parts[k].first));
    at.emplace_back(pos, k);
    size += parts[k].second.size() - parts[k].first.size();
  }
  std::sort(at.begin(), at.end());
  std::string out;
  out.reserve(size);
  std::size_t from = 0;
  for (const auto& [pos, k] : at) {
    out.append(tmpl.substr(from, pos - from));
    out.append(parts[k].second);
    from = pos + parts[k].first.size();
  }
  out.append(tmpl.substr(from));
  return out;
}

}  // namespace

PageLines box_lines(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const std::string& layer, const Rgb8& color) {
  PageLines l{layer, {}, color};
  auto corner = [&](int b) {
    return Eigen::Vector3f(b & 1 ? hi.x() : lo.x(), b & 2 ? hi.y() : lo.y(), b & 4 ? hi.z() : lo.z());
  };
  for (int a = 0; a < 8; ++a)
    for (int bit : {1, 2, 4})
      if (!(a & bit)) {
        l.segments_C.push_back(corner(a));
        l.segments_C.push_back(corner(a | bit));
      }
  return l;
}

std::string render_scene_page(const ScenePage& page) {
  json d;
  d["schema"] = "graspga.view/1";
  d["title"] = page.title;
  d["facts"] = facts_json(page.facts);
  d["notes"] = page.notes;
  const PageView& v = page.view;
  d["view"] = {{"fx", v.K.fx},
               {"fy", v.K.fy},
               {"cx", v.K.cx},
               {"cy", v.K.cy},
               {"width", v.K.width},
               {"height", v.K.height},
               {"X_CV", matrix_column_major(v.X_CV)},
               {"real_camera", v.real_camera},
               {"orbit_target_C", json::array({v.orbit_target_C.x(), v.orbit_target_C.y(), v.orbit_target_C.z()})}};
  std::vector<std::string> layers;  // in order of first appearance
  std::set<std::string> seen;
  auto note_layer = [&](const std::string& name) {
    if (seen.insert(name).second) layers.push_back(name);
  };
  d["clouds"] = json::array();
  for (const auto& p : page.clouds) {
    note_layer(p.layer);
    d["clouds"].push_back(points_json(p));
  }
  d["meshes"] = json::array();
  for (const auto& m : page.meshes) {
    note_layer(m.layer);
    d["meshes"].push_back(mesh_json(m));
  }
  d["lines"] = json::array();
  for (const auto& l : page.lines) {
    note_layer(l.layer);
    d["lines"].push_back(lines_json(l));
  }
  d["items_heading"] = page.items_heading;
  d["selected_item"] =
      page.items.empty() ? -1 : std::clamp(page.selected_item, 0, static_cast<int>(page.items.size()) - 1);
  d["items"] = json::array();
  for (const auto& item : page.items) {
    json it = {
        {"label", item.label}, {"facts", facts_json(item.facts)}, {"meshes", json::array()}, {"lines", json::array()}};
    for (const auto& m : item.meshes) {
      note_layer(m.layer);
      it["meshes"].push_back(mesh_json(m));
    }
    for (const auto& l : item.lines) {
      note_layer(l.layer);
      it["lines"].push_back(lines_json(l));
    }
    d["items"].push_back(it);
  }
  const std::set<std::string> hidden(page.hidden_layers.begin(), page.hidden_layers.end());
  d["layers"] = json::array();
  for (const auto& name : layers) d["layers"].push_back({{"name", name}, {"visible", !hidden.count(name)}});

  // The data sits in a <script type="application/json">: a "</" inside a string would end
  // it, so it is written "<\/" (the same string to a JSON parser).
  std::string data = d.dump(-1, ' ', false, json::error_handler_t::replace);
  for (std::size_t at = data.find("</"); at != std::string::npos; at = data.find("</", at + 3))
    data.replace(at, 2, "<\\/");
  std::string title = page.title;
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"&", "&amp;"}, {"<", "&lt;"}, {">", "&gt;"}})
    for (std::size_t at = title.find(from); at != std::string::npos; at = title.find(from, at + to.size()))
      title.replace(at, from.size(), to);
  const std::string three = std::string(page_assets::kThreeJs) + "\n" + page_assets::kOrbitControlsJs;
  return fill(page_assets::kTemplateHtml, {{"@GRASPGA_TITLE@", title},
                                           {"/*@GRASPGA_THREE@*/", three},
                                           {"@GRASPGA_DATA@", data},
                                           {"/*@GRASPGA_APP@*/", page_assets::kAppJs}});
}

}  // namespace graspga
