#pragma once

// One polish's counts added into another's (PolishResult). A polish made of parts counts all of
// their work and the moves of the parts whose end it keeps: the ascent on blended normals and the
// ascent after it, and each hop's ascent (polish.cpp), and a restart's screen and the polish that
// goes on from it (polish_schedule.cpp, PolishOptions::screen_steps).

#include "trigrasp/planner/polish.h"

namespace trigrasp::internal {

// What `part` cost, kept or not: its evaluations, those unevaluable, its steps and of them those
// on blended normals.
inline void AddPolishWork(const PolishResult& part, PolishResult* into) {
  into->evaluations += part.evaluations;
  into->unevaluable += part.unevaluable;
  into->iterations += part.iterations;
  into->smooth_iterations += part.smooth_iterations;
}

// What `part` moved, for a part whose end is kept: its accepted steps, edge crossings, steps
// stopped on a boundary edge and hops.
inline void AddPolishMoves(const PolishResult& part, PolishResult* into) {
  into->accepted += part.accepted;
  into->crossings += part.crossings;
  into->boundary_stops += part.boundary_stops;
  into->hops += part.hops;
}

}  // namespace trigrasp::internal
