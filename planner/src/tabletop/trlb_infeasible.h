#pragma once
// A sound, cheap proof that no plan exists, for TRLB's `infeasible` status: a group of objects
// that can never leave the neighbourhood of where they stand while one of them has its goal
// outside it.
//
// The argument: give each object j of a group G the box Y_j = [p_j - rho, p_j + rho]^2
// clipped to the table positions of its centre. Every object starts inside its box. Consider
// the first pick-and-place that puts an object i of G outside Y_i: the other members are
// still inside their boxes, so if every table position of i outside its box overlaps some
// member j wherever j is in Y_j (its distance to every corner of Y_j is below r_i + r_j), that
// place is never free and no such first move exists. Objects outside G are ignored (they may
// go anywhere; they could only block more). So when the condition holds for every member and
// some member's goal lies outside its box, that goal is never reached.
//
// Whether "every position outside the box is covered" holds is decided exactly up to a margin:
// the uncovered set, with the covering disks shrunk and the region grown by a small margin, is
// compact, so when it is not empty its lowest-leftmost point is a vertex of the arrangement
// of its boundary curves or an extreme point of one circle; every such candidate is computed
// and tested with half the margin, which absorbs rounding. Answering "not proven" is always
// safe; the proof gives up beyond a work budget.
#include <cstddef>
#include <string>
#include <vector>

#include "rearrange/tabletop/instance.h"

namespace rearrange::tabletop {

// `group`: object indices. The index of a member whose goal is proven unreachable, or -1 (not
// proven within `work_budget` point tests, which it decrements).
int proveGroupFrozen(const Table& table, const std::vector<double>& radii,
                     const Arrangement& current, const Arrangement& goal,
                     const std::vector<int>& group, double rho, std::size_t& work_budget);

// Tries each strongly connected component of the dependency graph from `current` toward the
// instance's goal (`components`, a cycle of objects none of which can make room for another)
// and then all objects together, at a few box sizes. Empty when nothing is proven, else why.
std::string proveInfeasible(const Instance& instance, const Arrangement& current,
                            const std::vector<std::vector<int>>& components);

}  // namespace rearrange::tabletop
