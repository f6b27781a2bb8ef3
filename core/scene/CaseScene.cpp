#include <algorithm>
#include <cmath>

#include "core/contact/NeighbourSkin.hpp"
#include "core/scene/CaseParsing.hpp"

namespace liqdem::case_parsing {

using namespace case_json;
using case_vocabulary::kFaces;
using case_vocabulary::kPermeabilityLaws;
using case_vocabulary::kSeepageForces;
using case_vocabulary::kWaterUpdates;

namespace {

std::string axis_name(int a) { return std::string(1, "xyz"[a]); }

// An extent of n cells may miss n x cell_size by this fraction of n (JSON decimals such as
// 0.3 / 0.01 are not exact in binary).
constexpr double kCellFitTolerance = 1e-9;

// Refuses a grid of more cells than the limit, before anything of that size is allocated.
void check_cell_count(ObjectReader& r, const char* key, const std::array<double, 3>& counts,
                      const CaseLimits& limits) {
  const double cells = std::max(counts[0], 1.0) * std::max(counts[1], 1.0) * std::max(counts[2], 1.0);
  if (cells > static_cast<double>(limits.max_cells))
    r.error(key, format_number(counts[0]) + " x " + format_number(counts[1]) + " x " +
                     format_number(counts[2]) + " = " + format_number(cells) +
                     " water cells exceeds the limit of " + std::to_string(limits.max_cells) +
                     " cells (a larger cell_size makes fewer)");
}

DomainSpec parse_domain(const json& v, const std::string& path, const CaseLimits& limits,
                        CaseErrors& errors, bool& valid) {
  ObjectReader r(v, path, "domain", errors);
  DomainSpec d;
  const std::size_t before = errors.size();
  const auto size = r.vec3("size", positive("m"), Need::Optional, "");
  const auto cell_size = r.number("cell_size", positive("m"), Need::Optional, "");
  const json* counts_json = r.take("cell_counts");
  std::optional<std::array<int, 3>> counts;
  if (counts_json) counts = read_int3(*counts_json, r.path_of("cell_counts"), 1, errors);
  d.box.periodic_x = r.boolean("periodic_x", Need::Optional, "").value_or(false);
  if (!r.is_object()) {
    valid = false;
    return d;
  }
  if (counts_json && r.has("size")) {
    r.error("cell_counts", "give either size or cell_counts (with cell_size), not both");
  } else if (counts_json) {
    if (!r.has("cell_size"))
      r.error("cell_size", "required: edge of a cubic cell (a number > 0 m) with cell_counts");
    if (counts && cell_size) {
      d.cells = CellGridSpec{*cell_size, *counts};
      for (int a = 0; a < 3; ++a) d.box.hi[a] = (*counts)[a] * *cell_size;
      const auto& n = *counts;
      check_cell_count(r, "cell_counts", {double(n[0]), double(n[1]), double(n[2])}, limits);
    }
  } else if (!r.has("size")) {
    r.error_here("required: size [x, y, z] in m, or cell_counts with cell_size");
  } else if (size) {
    d.box.hi = *size;
    if (cell_size) {
      CellGridSpec grid{*cell_size, {}};
      std::array<double, 3> n_cells{};
      for (int a = 0; a < 3; ++a) n_cells[a] = std::round((*size)[a] / *cell_size);
      const std::size_t before_count = errors.size();
      check_cell_count(r, "cell_size", n_cells, limits);
      bool fits = errors.size() == before_count;
      for (int a = 0; fits && a < 3; ++a) {
        const double n = (*size)[a] / *cell_size;
        grid.counts[a] = static_cast<int>(std::lround(n));
        if (grid.counts[a] < 1 || std::abs(n - grid.counts[a]) > kCellFitTolerance * n) {
          errors.add(child_pointer(r.path_of("size"), std::size_t(a)),
                     "domain size along " + axis_name(a) + " (" + format_number((*size)[a]) +
                         " m) is not a whole number of cells of cell_size " +
                         format_number(*cell_size) + " m (" + format_number(n) + " cells)");
          fits = false;
        }
      }
      if (fits) {
        d.cells = grid;
        for (int a = 0; a < 3; ++a) d.box.hi[a] = grid.counts[a] * *cell_size;
      }
    }
  }
  valid = errors.size() == before;
  return d;
}

LogNormalRadii parse_radius(const json& v, const std::string& path, CaseErrors& errors,
                            bool& valid) {
  ObjectReader r(v, path, "radius", errors);
  const std::size_t before = errors.size();
  LogNormalRadii radius;
  const auto median = r.number("median", positive("m"), Need::Required, "median radius");
  const auto log_std =
      r.number("log_std", non_negative(), Need::Required, "standard deviation of ln(radius)");
  const json* clip = r.take("clip", Need::Required, "clip range [min, max] of the radius in m");
  std::optional<double> lo, hi;
  if (clip) {
    if (clip->is_array() && clip->size() == 2) {
      lo = read_number((*clip)[0], child_pointer(r.path_of("clip"), std::size_t(0)), positive("m"),
                       errors);
      hi = read_number((*clip)[1], child_pointer(r.path_of("clip"), std::size_t(1)), positive("m"),
                       errors);
      if (lo && hi && *lo > *hi) {
        r.error("clip", "expected [min, max] with min <= max, got [" + format_number(*lo) + ", " +
                            format_number(*hi) + "]");
        lo.reset();
      }
    } else {
      r.error("clip", std::string("expected [min, max] in m, got ") +
                          (clip->is_array() ? std::to_string(clip->size()) + " elements"
                                            : clip->type_name()));
    }
  }
  if (median && lo && hi && (*median < *lo || *median > *hi))
    r.error("median", "median radius " + format_number(*median) +
                          " m lies outside the clip range [" + format_number(*lo) + ", " +
                          format_number(*hi) + "] m");
  if (median) radius.median = *median;
  if (log_std) radius.log_std = *log_std;
  if (lo) radius.min = *lo;
  if (hi) radius.max = *hi;
  if (median && log_std && lo && hi && errors.size() == before &&
      radius.accepted_fraction() < LogNormalRadii::kLeastAcceptedFraction)
    r.error("log_std", "a spread of " + format_number(radius.log_std) + " puts only " +
                           format_number(radius.accepted_fraction()) + " of the log-normal draws inside the clip range [" +
                           format_number(radius.min) + ", " + format_number(radius.max) + "] m; at least " +
                           format_number(LogNormalRadii::kLeastAcceptedFraction) +
                           " is needed (draws outside are redrawn): narrow log_std or widen clip");
  valid = r.is_object() && errors.size() == before;
  return radius;
}

// Origin is left at NaN when not given: its default needs the domain.
LatticePacking parse_lattice(const json& v, const std::string& path, const CaseLimits& limits,
                          CaseErrors& errors, bool& valid) {
  ObjectReader r(v, path, "lattice", errors);
  const std::size_t before = errors.size();
  LatticePacking lattice;
  if (const json* c =
          r.take("counts", Need::Required, "elements along x, y, z (3 integers >= 1)")) {
    if (const auto counts = read_int3(*c, r.path_of("counts"), 1, errors)) {
      lattice.counts = *counts;
      if (lattice.count() > static_cast<std::int64_t>(limits.max_particles))
        r.error("counts", std::to_string(lattice.counts[0]) + " x " +
                              std::to_string(lattice.counts[1]) + " x " +
                              std::to_string(lattice.counts[2]) + " = " +
                              std::to_string(lattice.count()) + " particles exceeds the limit of " +
                              std::to_string(limits.max_particles) + " particles");
    }
  }
  if (const json* s = r.take("spacing", Need::Required,
                             "distance between lattice corners, a number > 0 m or [x, y, z]")) {
    if (s->is_number()) {
      if (const auto x = read_number(*s, r.path_of("spacing"), positive("m"), errors))
        lattice.spacing = Vec3::Constant(*x);
    } else if (const auto xyz = read_vec3(*s, r.path_of("spacing"), positive("m"), errors)) {
      lattice.spacing = *xyz;
    }
  }
  lattice.origin = r.vec3("origin", Range{.unit = "m"}, Need::Optional, "")
                       .value_or(Vec3::Constant(std::nan("")));
  lattice.jitter =
      r.number("jitter", interval(0.0, true, 0.5, false), Need::Optional, "").value_or(0.0);
  valid = r.is_object() && errors.size() == before;
  return lattice;
}

ParticleSpec parse_particles(const json& v, const std::string& path, bool starts_from_result,
                             const CaseLimits& limits, CaseErrors& errors, bool& generation_valid) {
  ObjectReader r(v, path, "particles", errors);
  ParticleSpec p;
  generation_valid = false;
  p.density = r.number("density", positive("kg/m^3"), Need::Required, "grain density").value_or(0);
  const json* lattice = r.take("lattice");
  const json* radius = r.take("radius");
  const json* seed = r.take("seed");
  if (!r.is_object()) return p;
  if (starts_from_result) {
    for (std::string_view key : {"lattice", "radius", "seed"})
      if (r.has(key))
        r.error(key, "not allowed with /start_from: the particles come from the earlier result");
    return p;
  }
  if (!lattice) r.error("lattice", "required: the lattice the elements start on (an object)");
  if (!radius) r.error("radius", "required: the log-normal radius distribution (an object)");
  if (!lattice || !radius) return p;
  ParticleGeneration g;
  bool lattice_ok = false, radius_ok = false, seed_ok = true;
  g.lattice = parse_lattice(*lattice, r.path_of("lattice"), limits, errors, lattice_ok);
  g.radius = parse_radius(*radius, r.path_of("radius"), errors, radius_ok);
  if (seed) {
    const auto s =
        read_integer(*seed, r.path_of("seed"), 0, std::numeric_limits<long long>::max(), errors);
    seed_ok = s.has_value();
    if (s) g.seed = static_cast<std::uint64_t>(*s);
  }
  p.generation = g;
  generation_valid = lattice_ok && radius_ok && seed_ok;
  return p;
}

ContactParameters parse_material(const json& v, const std::string& path, CaseErrors& errors) {
  ObjectReader r(v, path, "material", errors);
  ContactParameters c;
  const auto E = r.number("young_modulus", positive("Pa"), Need::Optional, "");
  const auto nu = r.number("poisson_ratio", interval(-1.0, false, 0.5, false), Need::Optional, "");
  const auto kn = r.number("normal_stiffness", positive("N/m"), Need::Optional, "");
  const auto ks = r.number("shear_stiffness", non_negative("N/m"), Need::Optional, "");
  const auto zeta = r.number("damping_ratio", interval(0.0, true, 1.0, false), Need::Optional, "");
  const auto e = r.number("restitution", interval(0.0, false, 1.0, true), Need::Optional, "");
  const auto mu = r.number("friction", non_negative(), Need::Required,
                           "Coulomb friction coefficient between particles");
  const auto mu_wall = r.number("wall_friction", non_negative(), Need::Optional, "");
  if (!r.is_object()) return c;

  const bool wave = r.has("young_modulus") || r.has("poisson_ratio");
  const bool direct = r.has("normal_stiffness") || r.has("shear_stiffness");
  if (wave && direct) {
    r.error_here(
        "give either young_modulus and poisson_ratio (wave theory) or normal_stiffness "
        "and shear_stiffness (direct), not both");
  } else if (!wave && !direct) {
    r.error_here(
        "required: the stiffness, either young_modulus and poisson_ratio (wave theory) "
        "or normal_stiffness and shear_stiffness (direct)");
  } else if (wave) {
    c.source = StiffnessSource::WaveTheory;
    for (std::string_view key : {"young_modulus", "poisson_ratio"})
      if (!r.has(key)) r.error(key, "required with wave-theory stiffness");
    c.young_modulus = E.value_or(0);
    c.poisson_ratio = nu.value_or(0);
  } else {
    c.source = StiffnessSource::Direct;
    for (std::string_view key : {"normal_stiffness", "shear_stiffness"})
      if (!r.has(key)) r.error(key, "required with direct stiffness");
    c.normal_stiffness = kn.value_or(0);
    c.shear_stiffness = ks.value_or(0);
  }

  if (r.has("damping_ratio") && r.has("restitution"))
    r.error_here("give either damping_ratio or restitution, not both");
  else if (!r.has("damping_ratio") && !r.has("restitution"))
    r.error_here(
        "required: the contact damping, damping_ratio (fraction of critical, in [0, 1)) "
        "or restitution (in (0, 1])");
  else if (zeta)
    c.damping_ratio = *zeta;
  else if (e) {
    // The interval above checks (0, 1]; the no-tension law's own floor (about e^-2) is the law's
    // to state, so its refusal becomes this key's error.
    try {
      c.damping_ratio = ContactParameters::damping_ratio_for_restitution(*e);
    } catch (const std::invalid_argument& refused) {
      r.error("restitution", refused.what());
    }
  }

  c.friction = mu.value_or(0);
  c.wall_friction = mu_wall.value_or(c.friction);
  return c;
}

WallSpec named_wall(DomainFace f, const Domain& box) {
  WallSpec w;
  w.face = f;
  w.name = std::string(face_name(f));
  const int axis = f == DomainFace::XLow || f == DomainFace::XHigh   ? 0
                   : f == DomainFace::YLow || f == DomainFace::YHigh ? 1
                                                                  : 2;
  const bool low = f == DomainFace::XLow || f == DomainFace::YLow || f == DomainFace::ZLow;
  w.point = low ? box.lo : box.hi;
  w.normal = Vec3::Zero();
  w.normal[axis] = low ? 1.0 : -1.0;
  return w;
}

std::vector<WallSpec> parse_walls(const json& v, const std::string& path, const Domain& box,
                                  bool domain_valid, CaseErrors& errors, bool& valid) {
  std::vector<WallSpec> walls;
  const std::size_t before = errors.size();
  if (!expect_array(v, path, errors)) {
    valid = false;
    return walls;
  }
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string p = child_pointer(path, i);
    if (v[i].is_string()) {
      const auto f = read_enum<DomainFace>(v[i], p, kFaces, errors);
      if (!f) continue;
      if (box.periodic_x && (*f == DomainFace::XLow || *f == DomainFace::XHigh)) {
        errors.add(p, "no wall on an x face when periodic_x is true");
        continue;
      }
      if (std::any_of(walls.begin(), walls.end(), [&](const WallSpec& w) { return w.face == f; })) {
        errors.add(p, "wall \"" + std::string(face_name(*f)) + "\" listed twice");
        continue;
      }
      walls.push_back(named_wall(*f, box));
    } else if (v[i].is_object()) {
      ObjectReader r(v[i], p, "wall_plane", errors);
      const auto point = r.vec3("point", Range{.unit = "m"}, Need::Required,
                                "a point of the plane [x, y, z] in m");
      const auto normal = r.vec3("normal", Range{}, Need::Required,
                                 "the plane's normal [x, y, z], pointing into the domain");
      if (!point || !normal) continue;
      if (!(normal->norm() > 0)) {
        r.error("normal", "expected a non-zero vector");
        continue;
      }
      const double tol = 1e-12 * box.size().norm();
      if (domain_valid &&
          ((*point - box.lo).minCoeff() < -tol || (box.hi - *point).minCoeff() < -tol)) {
        r.error("point", "the point lies outside the domain box");
        continue;
      }
      walls.push_back({"wall_" + std::to_string(i), std::nullopt, *point, normal->normalized()});
    } else {
      errors.add(p, "expected a face name (" +
                        quoted_list(case_vocabulary::names_of<DomainFace>(kFaces)) +
                        ") or an object {point, normal}, got " + v[i].type_name());
    }
  }
  valid = errors.size() == before;
  return walls;
}

CellPermeability parse_permeability_law(const json& v, const std::string& path, double k_ref,
                                        CaseErrors& errors) {
  ObjectReader r(v, path, "permeability_law", errors);
  CellPermeability law;
  law.law = r.enumeration<PermeabilityLaw>("law", kPermeabilityLaws, Need::Required,
                                           "\"constant\" or \"kozeny_carman\"")
                .value_or(PermeabilityLaw::Constant);
  const bool kc = law.law == PermeabilityLaw::KozenyCarman;
  law.reference_porosity =
      r.number("reference_porosity", interval(0.0, false, 1.0, false), kc ? Need::Required : Need::Optional,
               "the porosity n_ref at which the cells have the water's permeability")
          .value_or(law.reference_porosity);
  law.max_permeability = r.number("max_permeability", positive("m/s"), Need::Optional, "")
                             .value_or(law.max_permeability);
  if (!kc && r.is_object()) {
    for (const char* key : {"reference_porosity", "max_permeability"})
      if (r.has(key)) r.error(key, "only a \"kozeny_carman\" law takes this key");
    return law;
  }
  if (!std::isnan(law.max_permeability) && law.max_permeability < k_ref)
    r.error("max_permeability", "expected at least the water's permeability " + format_number(k_ref) +
                                    " m/s (a cell of clear water must not resist flow more than the reference bed), got " +
                                    format_number(law.max_permeability));
  if (law.reference_porosity >= CellPermeability::kDefaultMaxPorosity && std::isnan(law.max_permeability))
    r.error("reference_porosity", "at or above " + format_number(CellPermeability::kDefaultMaxPorosity) +
                                      ", the porosity of the default cap: give max_permeability");
  return law;
}

std::optional<WaterSpec> parse_water(const json& v, const std::string& path, const DomainSpec& d,
                                     bool domain_valid, CaseErrors& errors) {
  ObjectReader r(v, path, "water", errors);
  WaterSpec w;
  w.unit_weight = r.number("unit_weight", positive("N/m^3"), Need::Optional, "").value_or(w.unit_weight);
  w.bulk_modulus = r.number("bulk_modulus", positive("Pa"), Need::Optional, "").value_or(w.bulk_modulus);
  w.permeability =
      r.number("permeability", positive("m/s"), Need::Required, "Darcy permeability k").value_or(0);
  if (const json* law = r.take("permeability_law"))
    w.permeability_law = parse_permeability_law(*law, r.path_of("permeability_law"), w.permeability, errors);
  w.update = r.enumeration<WaterUpdate>("update", kWaterUpdates, Need::Optional, "")
                 .value_or(w.update);
  w.seepage_force = r.enumeration<SeepageForce>("seepage_force", kSeepageForces, Need::Optional, "")
                        .value_or(w.seepage_force);
  if (const json* f = r.take("drained_faces"))
    w.drained_faces = parse_faces(*f, r.path_of("drained_faces"), d.box.periodic_x, errors);
  w.coupling_interval = parse_coupling_interval(r).value_or(0);
  if (const json* s = r.take("sources"); s && expect_array(*s, r.path_of("sources"), errors)) {
    for (std::size_t i = 0; i < s->size(); ++i) {
      if (auto src =
              parse_cell_source((*s)[i], child_pointer(r.path_of("sources"), i), d.cells,
                                domain_valid, std::numeric_limits<double>::infinity(), errors))
        w.sources.push_back(*src);
    }
  }
  if (const json* c = r.take("record_cells"))
    w.record_cells = parse_cells(*c, r.path_of("record_cells"), d.cells, domain_valid, errors);
  if (!r.is_object()) return std::nullopt;
  if (domain_valid && !d.cells)
    errors.add(path,
               "water needs a cell grid: give /scene/domain/cell_size (with size or "
               "cell_counts)");
  return w;
}

TimeStepSpec parse_time_step(const json& v, const std::string& path, CaseErrors& errors) {
  ObjectReader r(v, path, "time_step", errors);
  TimeStepSpec t;
  t.value = r.number("value", positive("s"), Need::Optional, "");
  t.safety_factor =
      r.number("safety_factor", interval(0.0, false, 1.0, true), Need::Optional, "").value_or(t.safety_factor);
  if (r.has("value") && r.has("safety_factor"))
    r.error_here(
        "give either value (a fixed step) or safety_factor (of the stable limit), not both");
  return t;
}

// Checks that need both the generated particles and the domain.
void check_generation_fits(const SceneSpec& s, ParticleGeneration& g, const std::string& path,
                           CaseErrors& errors) {
  const Domain& box = s.domain.box;
  const double r_max = g.radius.max;
  LatticePacking& L = g.lattice;
  const std::string lattice_path = path + "/particles/lattice";
  for (int a = 0; a < 3; ++a)
    if (std::isnan(L.origin[a])) L.origin[a] = box.lo[a] + 0.5 * L.spacing[a];

  if (s.domain.cells && s.domain.cells->cell_size < 2.0 * r_max)
    errors.add(path + "/domain/cell_size", "cell_size " + format_number(s.domain.cells->cell_size) +
                                               " m is smaller than the largest particle diameter " +
                                               format_number(2 * r_max) +
                                               " m (2 x /scene/particles/radius/clip/1)");

  for (int a = 0; a < 3; ++a) {
    const double gap = L.spacing[a] * (1.0 - 2.0 * L.jitter);
    if (L.counts[a] > 1 && gap < 2.0 * r_max) {
      errors.add(
          lattice_path + "/spacing",
          "elements would overlap at the start: spacing x (1 - 2 jitter) = " + format_number(gap) +
              " m along " + axis_name(a) + " is less than the largest particle diameter " +
              format_number(2 * r_max) + " m");
      break;
    }
  }
  const double slack = 1e-12 * box.size().norm();
  for (int a = 0; a < 3; ++a) {
    const double reach = L.jitter * L.spacing[a] + r_max;
    const double first = L.origin[a], last = L.origin[a] + (L.counts[a] - 1) * L.spacing[a];
    if (a == 0 && box.periodic_x) {
      // Across the periodic face the last and first columns are one spacing apart at most.
      if (L.counts[0] * L.spacing[0] > box.length_x() + slack || first < box.lo.x() ||
          first >= box.hi.x())
        errors.add(lattice_path,
                   "the lattice does not fit the periodic x length: counts[0] x spacing = " +
                       format_number(L.counts[0] * L.spacing[0]) + " m must be <= " +
                       format_number(box.length_x()) + " m, with the origin inside the domain");
      continue;
    }
    if (first - reach < box.lo[a] - slack || last + reach > box.hi[a] + slack)
      errors.add(lattice_path, "the lattice does not fit in the domain along " + axis_name(a) +
                                   ": elements span [" + format_number(first - reach) + ", " +
                                   format_number(last + reach) +
                                   "] m (centres, jitter and largest radius), the domain [" +
                                   format_number(box.lo[a]) + ", " + format_number(box.hi[a]) +
                                   "] m");
  }
  // The neighbour grid needs at least 3 cells of one cut-off (2 r_max + skin) along a periodic
  // x. Without a given skin the engine's default, from the radii the lattice will draw; that draw
  // (one per particle) is made only when the default skin's largest value, 0.2 x 2 r_max, would
  // not fit, since every drawn radius is at most r_max (the margin covers the mean's rounding).
  const double largest_default_skin = 0.4 * r_max * (1.0 + 1e-9);
  const bool fits_any_default_skin =
      !s.neighbour_skin && box.length_x() >= 3.0 * (2.0 * r_max + largest_default_skin);
  if (box.periodic_x && !fits_any_default_skin) {
    const double skin = s.neighbour_skin
                            ? *s.neighbour_skin
                            : default_neighbour_skin(g.radius.draw(L.count(), g.seed));
    const double needed = 3.0 * (2.0 * r_max + skin);
    if (box.length_x() < needed)
      errors.add(path + "/domain",
                 "periodic x needs the domain at least 3 x (largest diameter + neighbour skin) = " +
                     format_number(needed) + " m long in x, got " + format_number(box.length_x()) +
                     " m");
  }
  for (std::size_t i = 0; i < s.walls.size(); ++i) {
    const WallSpec& w = s.walls[i];
    if (w.face) continue;  // a face wall is covered by the domain fit above
    double closest = std::numeric_limits<double>::infinity();
    for (int corner = 0; corner < 8; ++corner) {
      Vec3 x;
      for (int a = 0; a < 3; ++a)
        x[a] = L.origin[a] + ((corner >> a) & 1 ? (L.counts[a] - 1) * L.spacing[a] : 0.0);
      closest = std::min(closest, (x - w.point).dot(w.normal));
    }
    const double reach = L.jitter * L.spacing.norm() + r_max;
    if (closest < reach)
      errors.add(path + "/walls/" + std::to_string(i),
                 "lattice elements start behind or against this wall: the closest lattice corner "
                 "is " +
                     format_number(closest) + " m in front of it, needs at least " +
                     format_number(reach) + " m (jitter and largest radius)");
  }
}

}  // namespace

std::optional<int> parse_coupling_interval(ObjectReader& water) {
  constexpr long long kMost = 1000;
  const json* v = water.take("coupling_interval");
  if (!v) return std::nullopt;
  if (v->is_string()) {
    if (v->get<std::string>() == "auto") return 0;
    water.error("coupling_interval", "expected \"auto\" or an integer in [1, " + std::to_string(kMost) + "], got \"" +
                                         v->get<std::string>() + "\"");
    return std::nullopt;
  }
  const auto n = case_json::read_integer(*v, water.path_of("coupling_interval"), 1, kMost, water.errors());
  return n ? std::optional<int>(static_cast<int>(*n)) : std::nullopt;
}

std::vector<DomainFace> parse_faces(const json& v, const std::string& path, bool periodic_x,
                                    CaseErrors& errors) {
  std::vector<DomainFace> faces;
  if (!expect_array(v, path, errors)) return faces;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string p = child_pointer(path, i);
    const auto f = read_enum<DomainFace>(v[i], p, kFaces, errors);
    if (!f) continue;
    if (periodic_x && (*f == DomainFace::XLow || *f == DomainFace::XHigh))
      errors.add(p, "an x face cannot be drained when periodic_x is true: water crosses it");
    else if (std::find(faces.begin(), faces.end(), *f) != faces.end())
      errors.add(p, "face \"" + std::string(face_name(*f)) + "\" listed twice");
    else
      faces.push_back(*f);
  }
  return faces;
}

std::optional<CellIndex> parse_cell(const json& v, const std::string& path,
                                    const std::optional<CellGridSpec>& grid, bool domain_valid,
                                    CaseErrors& errors) {
  if (!grid) {
    if (domain_valid) errors.add(path, "a cell needs a cell grid: give /scene/domain/cell_size");
    return std::nullopt;
  }
  const auto c = read_int3(v, path, 0, errors);
  if (!c) return std::nullopt;
  if (!grid->contains(*c)) {
    errors.add(path, "cell [" + std::to_string((*c)[0]) + ", " + std::to_string((*c)[1]) + ", " +
                         std::to_string((*c)[2]) + "] is outside the grid of " +
                         std::to_string(grid->counts[0]) + " x " + std::to_string(grid->counts[1]) +
                         " x " + std::to_string(grid->counts[2]) +
                         " cells (indices from 0; the paper's (j, k, l) is [j-1, k-1, l-1])");
    return std::nullopt;
  }
  return c;
}

std::vector<CellIndex> parse_cells(const json& v, const std::string& path,
                                   const std::optional<CellGridSpec>& grid, bool domain_valid,
                                   CaseErrors& errors) {
  std::vector<CellIndex> cells;
  if (!expect_array(v, path, errors)) return cells;
  if (!grid) {
    if (domain_valid && !v.empty())
      errors.add(path, "cells need a cell grid: give /scene/domain/cell_size");
    return cells;
  }
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string p = child_pointer(path, i);
    const auto c = parse_cell(v[i], p, grid, domain_valid, errors);
    if (!c) continue;
    if (std::find(cells.begin(), cells.end(), *c) != cells.end())
      errors.add(p, "cell listed twice");
    else
      cells.push_back(*c);
  }
  return cells;
}

std::optional<CellSource> parse_cell_source(const json& v, const std::string& path,
                                            const std::optional<CellGridSpec>& grid,
                                            bool domain_valid, double default_end,
                                            CaseErrors& errors) {
  ObjectReader r(v, path, "cell_source", errors);
  const std::size_t before = errors.size();
  CellSource s;
  if (const json* c = r.take("cell", Need::Required, "the cell [ix, iy, iz], from 0")) {
    if (const auto cell = parse_cell(*c, r.path_of("cell"), grid, domain_valid, errors))
      s.cell = *cell;
  }
  const auto rate = r.number("inflow_rate", positive("m^3/s"), Need::Optional, "");
  const auto pressure = r.number("pressure", positive("Pa"), Need::Optional, "");
  s.start_time = r.number("start_time", non_negative("s"), Need::Optional, "").value_or(0.0);
  s.end_time = r.number("end_time", positive("s"), Need::Optional, "").value_or(default_end);
  if (!r.is_object()) return std::nullopt;
  if (r.has("inflow_rate") == r.has("pressure"))
    r.error_here(
        "give exactly one of inflow_rate (m^3/s into the cell) or pressure (Pa of excess "
        "pore pressure held in the cell)");
  else if (rate)
    s.drive = InflowRate{*rate};
  else if (pressure)
    s.drive = PrescribedPressure{*pressure};
  if (s.end_time <= s.start_time)
    r.error("end_time", "expected end_time > start_time (" + format_number(s.start_time) +
                            " s), got " + format_number(s.end_time) + " s");
  if (errors.size() != before) return std::nullopt;
  return s;
}

SceneSpec parse_scene(const json& v, const std::string& path, bool starts_from_result,
                      const CaseLimits& limits, CaseErrors& errors, SceneFacts& facts) {
  ObjectReader r(v, path, "scene", errors);
  SceneSpec s;
  if (const json* d = r.take("domain", Need::Required, "the domain box (an object)"))
    s.domain = parse_domain(*d, r.path_of("domain"), limits, errors, facts.domain_valid);
  bool generation_valid = false;
  if (const json* p = r.take("particles", Need::Required, "the particles (an object)"))
    s.particles = parse_particles(*p, r.path_of("particles"), starts_from_result, limits, errors,
                                  generation_valid);
  if (const json* m = r.take("material", Need::Required, "the grain material (an object)"))
    s.contact = parse_material(*m, r.path_of("material"), errors);
  if (const json* c = r.take("contact")) {
    ObjectReader cr(*c, r.path_of("contact"), "contact", errors);
    s.neighbour_skin = cr.number("neighbour_skin", positive("m"), Need::Optional, "");
  }
  if (const json* w = r.take("water")) {
    facts.water_declared = true;
    s.water = parse_water(*w, r.path_of("water"), s.domain, facts.domain_valid, errors);
  }
  facts.walls_valid = true;
  if (const json* w = r.take("walls"))
    s.walls = parse_walls(*w, r.path_of("walls"), s.domain.box, facts.domain_valid, errors,
                          facts.walls_valid);
  s.gravity =
      r.vec3("gravity", Range{.unit = "m/s^2"}, Need::Optional, "").value_or(s.gravity);
  if (const json* t = r.take("time_step"))
    s.time_step = parse_time_step(*t, r.path_of("time_step"), errors);
  s.threads = static_cast<int>(r.integer("threads", 0, 1024, Need::Optional, "").value_or(s.threads));
  if (facts.domain_valid && facts.walls_valid && generation_valid && s.particles.generation)
    check_generation_fits(s, *s.particles.generation, path, errors);
  return s;
}

}  // namespace liqdem::case_parsing
