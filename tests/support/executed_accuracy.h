#pragma once
// The bar of the executed-accuracy regression (issue 4) for one executed plan: success, no
// failure, max goal error < 5 mm, median < 2 mm, and every object undisturbed, at rest and on
// the table. Shared by the regression over seeded scenes and the tests of plans with stands.
#include <gtest/gtest.h>

#include "rearrange/sim/executor.h"

namespace rearrange::testing {

inline void expectExecutedAccurately(const sim::SimReport& r) {
  for (const sim::Failure& f : r.failures)
    ADD_FAILURE() << "action " << f.action << " " << f.kind << ": " << f.message;
  EXPECT_TRUE(r.success);
  EXPECT_LT(r.max_goal_error_mm, 5.0);
  EXPECT_LT(r.median_goal_error_mm, 2.0);
  for (const sim::ObjectResult& o : r.objects) {
    EXPECT_FALSE(o.disturbed) << "object " << o.id;
    EXPECT_TRUE(o.at_rest) << "object " << o.id;
    EXPECT_TRUE(o.on_table) << "object " << o.id;
  }
}

}  // namespace rearrange::testing
