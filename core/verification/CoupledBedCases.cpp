#include "core/verification/CoupledBedCases.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <utility>

#include "core/geometry/LatticePacking.hpp"
#include "core/integration/Simulation.hpp"
#include "core/specimen/InteriorPorosity.hpp"
#include "core/verification/WaterCases.hpp"
#include "core/water/CriticalGradient.hpp"
#include "core/water/SkemptonB.hpp"

namespace liqdem::verification {

namespace {

constexpr double kCell = 5e-3;      // m: the cell edge, five diameters
constexpr double kD = 1e-3;         // m: sphere diameter
constexpr int kCells = 6;           // water cells in the column's height
constexpr double kGridTop = kCells * kCell;
// The base wall sits below the grid so that every cell face lies delta above a layer's centre,
// delta^2 = r^2 - 4 r^3 / (3 d): there a face cuts the same solid fraction as the bed's volume
// holds, as any plane through a random packing does on average (Delesse), so the paper's
// fixed-cell transport, which depends on it, is seen as it would be in a random bed.
const double kWallZ = -(0.5e-3 - std::sqrt(0.25e-6 - 4 * 0.125e-9 / (3 * 1e-3)));
constexpr double kDensity = 2650;   // kg/m^3
constexpr double kKn = 5e3;         // N/m
constexpr double kArea = kCell * kCell;
constexpr double kGammaW = 9810.0;
constexpr double pi = std::numbers::pi;

ContactParameters contacts() {
  ContactParameters c;
  c.source = StiffnessSource::Direct;
  c.normal_stiffness = kKn;
  c.shear_stiffness = 0.8 * kKn;
  c.damping_ratio = 0.3;
  c.friction = 0.5;
  c.wall_friction = 0.0;  // frictionless walls: the vertical stress is the same at every depth
  return c;
}

// Mass-proportional viscous damping, -alpha m v, only to bring the test beds to rest in few
// steps; it vanishes at rest, so it changes no equilibrium the tests measure.
class ViscousDamping : public StepModel {
 public:
  explicit ViscousDamping(double alpha) : alpha_(alpha) {}
  std::string name() const override { return "test_damping"; }
  StepPhase phase() const override { return StepPhase::Body; }
  bool runs_inside_parallel_region() const override { return true; }
  void add_forces(StepContext& ctx) override {
    ParticleArrays& p = ctx.particles;
    for (std::size_t i = 0; i < p.size(); ++i) p.force[i] -= alpha_ * p.mass[i] * p.velocity[i];
  }

 private:
  double alpha_;
};

// 5 x 5 spheres per layer (periodic x, walls at y = 0 and y = kCell), layers from the base wall up.
ParticleArrays cubic_bed(int layers) {
  ParticleArrays p;
  for (int k = 0; k < layers; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i) p.add(Vec3((i + 0.5) * kD, (j + 0.5) * kD, kWallZ + (k + 0.5) * kD), kD / 2, kDensity);
  return p;
}

std::unique_ptr<Simulation> column(ParticleArrays particles, const Vec3& gravity, double damping) {
  Domain d;
  d.lo = Vec3(0, 0, kWallZ);
  d.hi = Vec3(kCell, kCell, 2 * kGridTop);
  d.periodic_x = true;
  std::vector<PlaneWall> walls;
  walls.emplace_back("y_lo", Vec3::Zero(), Vec3::UnitY());
  walls.emplace_back("y_hi", Vec3(0, kCell, 0), -Vec3::UnitY());
  walls.emplace_back("base", Vec3(0, 0, kWallZ), Vec3::UnitZ());
  SimulationSettings s;
  s.gravity = gravity;
  s.threads = 1;
  auto sim = std::make_unique<Simulation>(d, std::move(particles), contacts(), std::move(walls), s);
  sim->add_model(std::make_unique<ViscousDamping>(damping));
  return sim;
}

// ---- Loading under a plate: the top layer (straddling the grid top) moves as one rigid body,
// vertically only, carrying the applied stress; gravity off.

constexpr int kLayers = 31;          // 30 in the grid, the plate layer straddling its top
constexpr double kPreload = 10e3;    // Pa
constexpr double kIncrement = 2e3;   // Pa
constexpr double kDamping = 2000.0;  // 1/s, about the bed's fundamental frequency
constexpr long kSettle = 3000;       // steps for the damped bed to come to rest
// Springs in series from the wall to the plate: kLayers contacts of one diameter each.
constexpr double kStackHeight = kLayers * kD;

struct PlateBed {
  std::unique_ptr<Simulation> sim;
  std::size_t plate = 0;
  PoreWaterCoupling* water = nullptr;

  double plate_z() const { return sim->particles().position[sim->groups()[plate].members.front()].z(); }
  void set_stress(double sigma) { sim->groups()[plate].external_force = Vec3(0, 0, -sigma * kArea); }
};

struct Preloaded {
  ParticleArrays particles;
  ContactHistory history;
};

PlateBed plate_bed(ParticleArrays particles) {
  PlateBed b;
  b.sim = column(std::move(particles), Vec3::Zero(), kDamping);
  RigidGroup plate;
  plate.name = "plate";
  for (std::uint32_t i = 25 * (kLayers - 1); i < 25 * kLayers; ++i) plate.members.push_back(i);
  plate.prescribed_velocity[0] = [](double) { return 0.0; };
  plate.prescribed_velocity[1] = [](double) { return 0.0; };
  b.plate = b.sim->add_group(std::move(plate));
  b.set_stress(kPreload);
  return b;
}

// The bed at rest under the preload, shared by the tests.
const Preloaded& preloaded() {
  static const Preloaded state = [] {
    PlateBed b = plate_bed(cubic_bed(kLayers));
    b.sim->prepare();
    b.sim->run(2 * kSettle);
    Preloaded s{b.sim->particles(), b.sim->contact_history()};
    std::fill(s.particles.group.begin(), s.particles.group.end(), -1);
    return s;
  }();
  return state;
}

PlateBed continue_preloaded(std::unique_ptr<PoreWaterCoupling> water) {
  PlateBed b = plate_bed(preloaded().particles);
  b.sim->restore_contact_history(preloaded().history);
  if (water) {
    b.water = water.get();
    b.sim->add_model(std::move(water));
  }
  b.sim->prepare();
  return b;
}

// The water grid under the plate: its top face (inside the plate layer) is drained.
std::unique_ptr<PoreWaterCoupling> grid_under_plate(double Ew, double k, WaterTransport transport,
                                                    int coupling_interval) {
  Domain d;
  d.hi = Vec3(kCell, kCell, kGridTop);
  d.periodic_x = true;
  PoreWaterGrid grid(d, kCell, water_parameters(Ew, k, kGammaW), WaterUpdate::Implicit);
  grid.set_drained(DomainFace::ZHigh);
  grid.set_transport(transport);
  auto coupling = std::make_unique<PoreWaterCoupling>(std::move(grid));
  coupling->set_coupling_interval(coupling_interval);
  return coupling;
}

// Pore-volume-weighted mean excess pressure of the grid.
double mean_pressure(const PoreWaterGrid& g) {
  double sum = 0, volume = 0;
  for (std::size_t c = 0; c < g.cells().cell_count(); ++c) {
    sum += g.pressure(c) * g.pore_volume(c);
    volume += g.pore_volume(c);
  }
  return sum / volume;
}

}  // namespace

const CoupledBedSkeleton& coupled_bed_skeleton() {
  static const CoupledBedSkeleton s = [] {
    PlateBed b = continue_preloaded(nullptr);
    const double z0 = b.plate_z();
    b.set_stress(kPreload + kIncrement);
    b.sim->run(kSettle);
    CoupledBedSkeleton sk;
    sk.modulus = kIncrement / ((z0 - b.plate_z()) / kStackHeight);
    Domain d;
    d.hi = Vec3(kCell, kCell, kGridTop);
    d.periodic_x = true;
    PoreWaterGrid probe(d, kCell, water_parameters(1e6, 0.0, kGammaW));
    probe.reset_pore_volume(b.sim->particles());
    sk.porosity = 0;
    for (std::size_t c = 0; c < probe.cells().cell_count(); ++c) sk.porosity += probe.porosity(c) / kCells;
    sk.stack_modulus = kKn / kD;
    return sk;
  }();
  return s;
}


UndrainedLoading undrained_loading(WaterTransport transport, int coupling_interval) {
  const CoupledBedSkeleton& s = coupled_bed_skeleton();
  const double Ew = s.porosity * s.modulus;
  PlateBed b = continue_preloaded(grid_under_plate(Ew, 0.0, transport, coupling_interval));
  b.sim->run(10);
  b.set_stress(kPreload + kIncrement);
  b.sim->run(kSettle);
  const PoreWaterGrid& g = b.water->grid();
  double interior = 0;
  for (int c = 1; c < kCells - 1; ++c) interior += g.pressure(c) / (kCells - 2);
  return {interior / kIncrement, skempton_B(s.porosity, s.modulus, Ew), g.pressure(0) / kIncrement,
          g.pressure(kCells - 1) / kIncrement};
}

double terzaghi_degree_of_consolidation(double T) {
  double sum = 0;
  for (int m = 0; m < 200; ++m) {
    const double M = (2 * m + 1) * std::numbers::pi / 2;
    sum += 2 / (M * M) * std::exp(-M * M * T);
  }
  return 1 - sum;
}

Consolidation consolidation(WaterTransport transport, double T_max, int coupling_interval) {
  const CoupledBedSkeleton& s = coupled_bed_skeleton();
  const double Ew = 9 * s.porosity * s.modulus;  // B = 0.9
  Consolidation out;
  out.B = skempton_B(s.porosity, s.modulus, Ew);
  const double t_c = 0.04;  // s, H^2 / c_v
  const double cv = kGridTop * kGridTop / t_c;
  out.permeability = cv * kGammaW / (s.modulus * out.B);
  PlateBed b = continue_preloaded(grid_under_plate(Ew, out.permeability, transport, coupling_interval));
  b.sim->run(10);
  b.set_stress(kPreload + kIncrement);
  const double start = b.sim->time();
  out.worst = 0;
  for (double T : {0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0}) {
    if (T > T_max) break;
    while (b.sim->time() - start < T * t_c) b.sim->step();
    const double U = 1 - mean_pressure(b.water->grid()) / (out.B * kIncrement);
    out.curve.push_back({T, U, terzaghi_degree_of_consolidation(T)});
    if (T >= 0.1) out.worst = std::max(out.worst, std::abs(U - terzaghi_degree_of_consolidation(T)));
  }
  return out;
}

Heave upward_seepage_heave(SeepageForceForm form) {
  constexpr int kBedLayers = 20;
  const Vec3 g(0, 0, -9.81);
  const double Gs = kDensity * 9.81 / kGammaW;
  const double z_top = kWallZ + kBedLayers * kD;  // top of the top layer
  const double L = z_top - kWallZ;
  const double n = 1 - 25 * kBedLayers * (pi / 6 * kD * kD * kD) / (kArea * L);
  const double i_c = critical_hydraulic_gradient(Gs, n);
  auto sim = column(cubic_bed(kBedLayers), g, kDamping);
  sim->prepare();
  sim->run(kSettle);  // settle under gravity before the water comes in
  Domain d;
  d.hi = Vec3(kCell, kCell, kGridTop);
  d.periodic_x = true;
  PoreWaterGrid grid(d, kCell, water_parameters(1e7, 1e-2, kGammaW), WaterUpdate::Implicit);
  grid.set_drained(DomainFace::ZHigh);
  grid.set_prescribed_pressure(0, 0.0);
  auto model = std::make_unique<PoreWaterCoupling>(std::move(grid), PoreWaterCouplingOptions{form});
  PoreWaterCoupling* water = model.get();
  sim->add_model(std::move(model));
  sim->prepare();
  const PlaneWall& base = sim->walls()[2];
  const double expected = form == SeepageForceForm::BedVolume ? i_c : Gs - 1;
  // Pressure that makes the mean gradient across the bed i: the steady profile is linear from
  // the bottom cell's centre to the drained top, with P_0 on the bed below that centre.
  const double P_per_i = kGammaW * L * (kGridTop - 0.5 * kCell) / (z_top - 0.5 * kCell);
  std::vector<std::pair<double, double>> samples;  // (i, wall force)
  const long ramp = 6000;
  double weight = 0;
  for (long s = 0; s <= ramp; ++s) {
    const double i = expected * (0.3 + 0.75 * s / ramp);
    water->grid().set_prescribed_pressure(0, i * P_per_i);
    sim->step();
    if (s == 0) weight = -base.force_on_wall.z();
    if (s % 100 == 0 && s > 1000) {
      // The gradient actually present: bed bottom P_0, bed top interpolated between centres.
      const PoreWaterGrid& wg = water->grid();
      const double w = (z_top - 3.5 * kCell) / kCell;
      const double p_top = (1 - w) * wg.pressure(3) + w * wg.pressure(4);
      samples.push_back({(wg.pressure(0) - p_top) / (kGammaW * L), -base.force_on_wall.z()});
    }
  }
  // Least-squares line through the samples where the bed still rests (wall force > 20 %).
  double sx = 0, sy = 0, sxx = 0, sxy = 0, m = 0;
  for (auto [i, f] : samples)
    if (f > 0.2 * weight) {
      sx += i, sy += f, sxx += i * i, sxy += i * f, ++m;
    }
  const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
  const double i_heave = -(sy - slope * sx) / m / slope;
  return {i_heave, i_c, Gs - 1, n, static_cast<int>(m)};
}

namespace {

constexpr double kRandomCell = 2e-3;  // m: 1.7 of the largest grain diameters
constexpr int kWaterCells = 3;        // clear water between the bed and the drained top

struct SettledRandomBed {
  ParticleArrays particles;
  ContactHistory history;
};

Domain random_bed_domain(const RandomBedSize& size) {
  const double W = size.cells_across * kRandomCell;
  return Domain{Vec3(0, 0, -kRandomCell), Vec3(W, W, (size.bed_cells + kWaterCells) * kRandomCell), true};
}

std::unique_ptr<Simulation> random_bed_simulation(const RandomBedSize& size, ParticleArrays particles) {
  const Domain d = random_bed_domain(size);
  std::vector<PlaneWall> walls;
  walls.emplace_back("y_lo", Vec3::Zero(), Vec3::UnitY());
  walls.emplace_back("y_hi", Vec3(0, d.hi.y(), 0), -Vec3::UnitY());
  walls.emplace_back("base", Vec3::Zero(), Vec3::UnitZ());
  SimulationSettings s;
  s.threads = 1;
  return std::make_unique<Simulation>(d, std::move(particles), contacts(), std::move(walls), s);
}

// Grains enough for the bed to fill bed_cells at porosity 0.4, dropped from a jittered lattice
// (1.3 mm apart, 3 % jitter) and brought to rest: 0.12 s of fall and settling on the contacts'
// damping, then 0.03 s with mass damping.
const SettledRandomBed& settled_random_bed(const RandomBedSize& size) {
  static std::map<std::pair<int, int>, SettledRandomBed> beds;
  const auto key = std::make_pair(size.cells_across, size.bed_cells);
  if (auto it = beds.find(key); it != beds.end()) return it->second;
  const double W = size.cells_across * kRandomCell;
  const double target = 0.6 * W * W * size.bed_cells * kRandomCell;
  LatticePacking lattice;
  constexpr double spacing = 1.3e-3;
  const int across = static_cast<int>(W / spacing);
  // Layers enough for grains of 4e-10 m^3, under the mean (5.6e-10): the loop below stops early.
  lattice.counts = {across, across, static_cast<int>(target / (across * across * 4e-10)) + 2};
  lattice.spacing = Vec3::Constant(spacing);
  lattice.origin = Vec3(0.5 * spacing, 0.5 * (W - (across - 1) * spacing), 0.7e-3);
  lattice.jitter = 0.03;
  const LogNormalRadii radii{0.5e-3, 0.15, 0.4e-3, 0.6e-3};
  // The lattice's grains from the bottom up until their volume makes the bed.
  const ParticleArrays all = lattice.generate(radii, kDensity, 11);
  ParticleArrays grains;
  double volume = 0;
  for (std::size_t i = 0; i < all.size() && volume < target; ++i) {
    grains.add(all.position[i], all.radius[i], kDensity);
    volume += all.volume(i);
  }
  auto sim = random_bed_simulation(size, std::move(grains));
  sim->prepare();
  sim->run(static_cast<long long>(0.12 / sim->time_step()));
  sim->add_model(std::make_unique<ViscousDamping>(kDamping));
  sim->prepare();
  sim->run(static_cast<long long>(0.03 / sim->time_step()));
  SettledRandomBed bed{sim->particles(), sim->contact_history()};
  return beds.emplace(key, std::move(bed)).first->second;
}

}  // namespace

RandomBedHeave random_bed_heave(SeepageForceForm form, const CellPermeability& permeability, const RandomBedSize& size) {
  const SettledRandomBed& bed = settled_random_bed(size);
  auto sim = random_bed_simulation(size, bed.particles);
  sim->restore_contact_history(bed.history);
  sim->add_model(std::make_unique<ViscousDamping>(kDamping));
  const ParticleArrays& p = sim->particles();
  const Domain domain = random_bed_domain(size);
  const double W = domain.size().x(), A = W * W;

  double solid = 0, top = 0, r_max = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    solid += p.volume(i);
    top = std::max(top, p.position[i].z() + p.radius[i]);
    r_max = std::max(r_max, p.radius[i]);
  }
  // The interior: one largest diameter clear of the walls and the base, two of the highest top.
  const double d_max = 2 * r_max;
  const SpecimenBox interior{Vec3(0, d_max, d_max), Vec3(W, W - d_max, top - 2 * d_max)};
  const double n = interior_porosity(p, interior, domain).porosity;
  const double L = solid / (A * (1 - n));
  const double Gs = kDensity * 9.81 / kGammaW;
  const double i_c = critical_hydraulic_gradient(Gs, n);

  PoreWaterGrid grid(domain, kRandomCell, water_parameters(1e7, 1e-2, kGammaW), WaterUpdate::Implicit);
  grid.set_permeability_law(permeability);
  grid.set_drained(DomainFace::ZHigh);
  const CellGrid& cells = grid.cells();
  std::vector<std::size_t> reservoir, above;
  // The first layer of cells wholly above the highest grain: the water over the bed.
  const int above_layer = static_cast<int>(std::ceil((top - domain.lo.z()) / kRandomCell));
  for (std::size_t c = 0; c < cells.cell_count(); ++c) {
    if (cells.ijk(c)[2] == 0) reservoir.push_back(c);
    if (cells.ijk(c)[2] == above_layer) above.push_back(c);
  }
  for (std::size_t c : reservoir) grid.set_prescribed_pressure(c, 0.0);
  auto model = std::make_unique<PoreWaterCoupling>(std::move(grid), PoreWaterCouplingOptions{form});
  model->set_coupling_interval(1);
  PoreWaterCoupling* water = model.get();
  sim->add_model(std::move(model));
  sim->prepare();

  const PlaneWall& base = sim->walls()[2];
  const double expected = form == SeepageForceForm::BedVolume ? i_c : Gs - 1;
  std::vector<std::pair<double, double>> samples;  // (i, wall force)
  std::vector<double> bed_share;                   // (P0 - P above) / P0 at each sample
  const long ramp = 12000;
  double weight = 0;
  for (long s = 0; s <= ramp; ++s) {
    const double i = expected * (0.3 + 0.85 * s / ramp);
    for (std::size_t c : reservoir) water->grid().set_prescribed_pressure(c, i * kGammaW * L);
    sim->step();
    if (s == 0) weight = -base.force_on_wall.z();
    if (s % 100 == 0 && s > 2000) {
      double p_above = 0;
      for (std::size_t c : above) p_above += water->grid().pressure(c) / static_cast<double>(above.size());
      samples.push_back({i, -base.force_on_wall.z()});
      bed_share.push_back(1 - p_above / (i * kGammaW * L));
    }
  }
  double sx = 0, sy = 0, sxx = 0, sxy = 0, m = 0, share = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const auto [i, f] = samples[k];
    if (f <= 0.2 * weight) continue;
    sx += i, sy += f, sxx += i * i, sxy += i * f, ++m;
    share += bed_share[k];
  }
  const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
  const double i_heave = -(sy - slope * sx) / m / slope;
  RandomBedHeave out;
  out.gradient = i_heave;
  out.bed_gradient = i_heave * share / m;
  out.critical_gradient = i_c;
  out.Gs_minus_1 = Gs - 1;
  out.interior_porosity = n;
  out.bed_height = L;
  out.surface_depth_cells = (domain.hi.z() - L) / kRandomCell;
  out.grains = static_cast<int>(p.size());
  out.samples = static_cast<int>(m);
  return out;
}

}  // namespace liqdem::verification
