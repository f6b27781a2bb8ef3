#pragma once
// A stage's life: built from the run and its spec (setting up its boundaries, loads and models),
// stepped until its end event or spec.end.time, finished into its typed result (removing what it
// set up). Each stage type is a class with this shape, one file pair each:
//
//   class XStage {
//    public:
//     XStage(StageRun& run, const StageSpec& spec, const XLoading& loading);  // set up
//     SeriesProbe probe();                 // the series only this stage can record ({} for none)
//     bool due(double stage_time) const;   // whether after_step must see the step reaching it
//     bool after_step(double stage_time);  // observes a step; true when the stage's end came
//     XResult finish(double ran);          // tears down; ran: the simulated time it ran
//   };
//
// Between the steps a stage (or a record, or a health check) must see, the simulation runs
// without stopping, so a stage states its next event honestly: one whose after_step integrates
// or checks something every step says due() always.
//
// StageTable.cpp picks the class by the loading's type; a loading without one does not compile.
#include "core/stages/StageRun.hpp"

namespace liqdem {

// One stage of type S from set-up to its result.
template <class S, class Loading>
auto run_stage_object(StageRun& run, const StageSpec& spec, const Loading& loading) {
  S stage(run, spec, loading);
  StageRecorder recorder(run, spec, stage.probe());
  const double ran = run_stage_steps(run, recorder, spec.end.time,
                                     {[&](double stage_time) { return stage.due(stage_time); },
                                      [&](double stage_time) { return stage.after_step(stage_time); }});
  return stage.finish(ran);
}

}  // namespace liqdem
