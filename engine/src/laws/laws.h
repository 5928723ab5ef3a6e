// The contact laws, one header each (the equations in its comment, its
// section of docs/model.md cited), as small policy types the force loops are
// compiled for: the scalar pair loop (pair_force.h), its AVX2 lanes
// (pair_avx2.cpp) and the wall loop (world.cpp). The normal force is one
// law; the tangential ones are registered here, once: a new law is its
// header, an entry of RATCHET_TANGENTIAL_LAWS and its scene value
// (TangentialLaw in ratchet/scene.h, its name in io/scene_io.cpp).
#pragma once

#include "laws/normal_lens.h"
#include "laws/tangential_classic.h"
#include "laws/tangential_objective.h"
#include "laws/wall.h"
#include "ratchet/scene.h"

namespace ratchet {

#define RATCHET_TANGENTIAL_LAWS(X) X(ClassicTangential) X(ObjectiveTangential)

// Calls f.template operator()<L>() with the policy type L of `law`.
template <class F>
inline void with_tangential_law(TangentialLaw law, F&& f) {
#define RATCHET_TANGENTIAL_CASE(L)            \
  if (law == L::kind) {                       \
    f.template operator()<L>();               \
    return;                                   \
  }
  RATCHET_TANGENTIAL_LAWS(RATCHET_TANGENTIAL_CASE)
#undef RATCHET_TANGENTIAL_CASE
}

}  // namespace ratchet
