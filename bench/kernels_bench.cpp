// Micro-benchmarks of the DEM step's parts on the smallest settled bed of the packing case
// (bench/SettledBed.hpp, N = 5000, cached in ./bench-cache as for liqdem_packing_bench): the
// Cundall pair law per contact, the neighbour-list build per particle and a whole step per
// particle on 1 and 2 threads.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "bench/SettledBed.hpp"
#include "core/contact/CundallContact.hpp"

using namespace liqdem;
using namespace liqdem::bench;

namespace {

constexpr std::size_t kBedSize = 5000;

const Bed& small_bed() {
  static const Bed bed = settled_bed(kBedSize, "bench-cache");
  return bed;
}

// The bed's touching pairs after a few hundred steps, laid out as the pair law reads them.
struct TouchingPairs {
  std::vector<Vec3> d, vi, wi, vj, wj, shear;
  std::vector<double> d2, ri, rj, kn, cn;
  TangentialLaw law{};
  double listed_per_particle = 0;  // neighbour-list entries
};

TouchingPairs touching_pairs() {
  Simulation sim = make_simulation(small_bed(), 1);
  sim.run(200);
  const ParticleArrays& p = sim.particles();
  const NeighbourList& nl = sim.neighbours();
  const ContactLaw& law = sim.contact_law();
  const double L = sim.domain().length_x();
  TouchingPairs c;
  c.law = {law.shear_ratio(), std::sqrt(law.shear_ratio()), law.parameters().friction};
  c.listed_per_particle = static_cast<double>(nl.pair_count()) / p.size();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = nl.first[i]; k < nl.first[i + 1]; ++k) {
      const std::uint32_t j = nl.neighbour[k];
      Vec3 d = p.position[j] - p.position[i];
      d.x() += nl.image[k] * L;
      const double rsum = p.radius[i] + p.radius[j];
      if (d.squaredNorm() > rsum * rsum) continue;
      const double kn = law.normal_stiffness(i, j);
      const double meff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
      c.d.push_back(d);
      c.d2.push_back(d.squaredNorm());
      c.vi.push_back(p.velocity[i]);
      c.wi.push_back(p.angular_velocity[i]);
      c.vj.push_back(p.velocity[j]);
      c.wj.push_back(p.angular_velocity[j]);
      c.shear.push_back(nl.shear[k]);
      c.ri.push_back(p.radius[i]);
      c.rj.push_back(p.radius[j]);
      c.kn.push_back(kn);
      c.cn.push_back(2.0 * law.damping_ratio() * std::sqrt(meff * kn));
    }
  return c;
}

// The law alone on data in cache: its arithmetic cost per touching pair.
void BM_PairContactForce(benchmark::State& state) {
  TouchingPairs c = touching_pairs();
  const std::size_t n = c.d.size();
  Vec3 sum = Vec3::Zero();
  ContactForce out;
  for (auto _ : state) {
    for (std::size_t k = 0; k < n; ++k) {
      const ContactSide i{c.ri[k], c.vi[k], c.wi[k]}, j{c.rj[k], c.vj[k], c.wj[k]};
      if (pair_contact_force(c.d[k], c.d2[k], i, j, c.kn[k], c.cn[k], c.law, kTimeStep,
                             c.shear[k], out))
        sum += out.force;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
  state.counters["touching_per_particle"] = static_cast<double>(n) / small_bed().particles.size();
  state.counters["listed_per_particle"] = c.listed_per_particle;
}
BENCHMARK(BM_PairContactForce);

// Binning, pair search and the carrying over of shear springs, per particle; the argument is the
// thread count.
void BM_NeighbourBuild(benchmark::State& state) {
  Simulation sim = make_simulation(small_bed(), 1);
  sim.run(200);
  ParticleArrays p = sim.particles();
  NeighbourList list = sim.neighbours();
  for (auto _ : state) {
    list.build(p, sim.domain(), static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(list.neighbour.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * p.size()));
}
BENCHMARK(BM_NeighbourBuild)->Arg(1)->Arg(2)->UseRealTime()->MeasureProcessCPUTime();

// One whole step (kicks, drift, pairs, walls) per particle; the argument is the thread count.
// Rates are per wall second; CPU time is summed over threads.
void BM_Step(benchmark::State& state) {
  Simulation sim = make_simulation(small_bed(), static_cast<int>(state.range(0)));
  sim.run(200);
  for (auto _ : state) sim.step();
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * small_bed().particles.size()));
  state.counters["threads"] = sim.threads();
}
BENCHMARK(BM_Step)->Arg(1)->Arg(2)->UseRealTime()->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
