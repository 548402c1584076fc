// The two routes of the cusp engine, as the pipeline needs them: the singular curve, the cusp
// condition, and the loci whose points are not cusps of that pair (each with its reason).
//  - paper: L1 L2 L3 Eq. 6 and Eq. 11 (u = row 1, v = column 1 of the derived adj(J));
//  - whitney: det dF and grad(det dF) . k of the pose map F = (L2^2, L3^2).
#pragma once
#include <array>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "elimination/factors.hpp"
#include "elimination/route.hpp"
#include "kinematics/slice_equations.hpp"
#include "roots/fiber.hpp"

namespace cuspidal {
namespace elimination {

// The equations of one route, as the back-substitution needs them.
struct RouteEquations {
  Route route = Route::Paper;
  SlicePolynomial curve;      // the singular curve (Eq. 6, or det dF)
  SlicePolynomial condition;  // the cusp condition (Eq. 11, or grad g . k)
  ZwPoly2 curve2, condition2;
  std::vector<Locus> loci;
  ZwPoly2 whitney_h3;                    // Whitney: the condition with the kernel from row 2
  std::array<ZwPoly2, 2> whitney_row1;   // Whitney: dL2^2/dtheta1, dL2^2/dalpha
  // The paper route falls back on Whitney's conditions at points where every row and column
  // of adj(J) vanishes; they are built only when such a point turns up, once, by whichever
  // thread of the slice needs them first.
  const WhitneyEquations& whitney_of(const ScaledSlice& s) const {
    std::call_once(whitney_->once, [&] { whitney_->value.reset(new WhitneyEquations(whitney_equations(s))); });
    return *whitney_->value;
  }

 private:
  struct LazyWhitney {
    std::once_flag once;
    std::unique_ptr<WhitneyEquations> value;
  };
  std::unique_ptr<LazyWhitney> whitney_ = std::make_unique<LazyWhitney>();
};

// The paper route's loci: the pairs (k_a, k_b) whose common zeros make a row or column of adj(J)
// vanish (indices into PaperEquations::k), each with its key and reason.
struct KPairLocus {
  int a, b;
  const char* name;
  const char* reason;
};
const std::vector<KPairLocus>& paper_locus_pairs();
// Whitney's route: the locus (dL2^2/dtheta1, dL2^2/dalpha), where its condition degenerates, and
// (dL3^2/dtheta1, dL3^2/dalpha), where L3 = 0 can make the fiber undecidable by balls.
extern const char* const kWhitneyLocusName;
extern const char* const kWhitneyLocusReason;
extern const char* const kWhitneyL3LocusName;
extern const char* const kWhitneyL3LocusReason;

// A locus named by its key ("row1:k1=k5=0", "grad-L2=0") in words for user text, from its reason
// ("A2, B2, B3, B1 aligned or L2 = 0"); the key itself when it is not a locus of either route.
std::string locus_in_words(const std::string& name);

// Res_t(f1, f2) as a locus (its norm too).
Locus locus_from(const std::string& name, const std::string& reason, const ZwPoly2& f1, const ZwPoly2& f2,
                 const ScaledSlice& s);
// threads >= 2: the loci are built beside Eq. 11 (the result does not depend on it).
RouteEquations paper_route(const ScaledSlice& s, const ConstraintSystem& sys, int threads = 1);
RouteEquations whitney_route(const ScaledSlice& s);

}  // namespace elimination
}  // namespace cuspidal
