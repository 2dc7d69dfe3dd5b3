#pragma once
// The damping constant beta that makes a head-on collision rebound at exactly the restitution e.
//
// Tsuji's mapping beta = ln e / sqrt(ln^2 e + pi^2) (used by LIGGGHTS) is exact for a linear
// spring-dashpot whose force may turn attractive; with the normal force limited to F_n >= 0 (no
// attraction, the physical choice) and for Hertz's law it is not: a collision at e = 0.3 rebounds
// at ~0.40. Both laws are self-similar in the impact speed (Hertz with the delta^(1/4) damping of
// LIGGGHTS; linear trivially), so the restitution is a function of beta alone: we integrate the
// dimensionless collision  u'' = -K(u) - G(u) u'  (u(0) = 0, u'(0) = 1, RK4 with 4000 steps per
// contact) and solve e(beta) = e_target by bisection to 1e-12. (Measured: with the limit, Hertz and
// linear give the same e(beta) to 5 digits, e.g. beta = -1: e = 0.1353, beta = -0.3: e = 0.4510.)
#include "granular/contact_laws.h"

namespace airgrain {

enum class RestitutionMapping { exact, liggghts };

// Restitution of a head-on collision for a given beta (beta <= 0).
double collision_restitution(NormalModel model, double beta, bool limit_force);
// beta giving restitution e (0 < e <= 1).
double beta_for_restitution(NormalModel model, double e, bool limit_force,
                            RestitutionMapping mapping);

} // namespace airgrain
