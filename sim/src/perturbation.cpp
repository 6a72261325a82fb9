#include "rearrange/sim/perturbation.h"

#include <cmath>

#include "rearrange/tabletop/geometry.h"

namespace rearrange::sim {
namespace {

double readDeviation(JsonObjectReader& r, const char* key) {
  const Json* v = r.optional(key);
  if (!v) return 0;
  const double x = readFiniteNumber(*v, r.fieldPath(key));
  if (x < 0) throwFieldValue(r.fieldPath(key), "must be a non-negative standard deviation in mm", *v);
  return x;
}

// [lo, hi] with lo <= hi; lo >= min_lo, or lo > min_lo when strict.
std::optional<Range> readRange(JsonObjectReader& r, const char* key, double min_lo, bool strict) {
  const Json* v = r.optional(key);
  if (!v) return std::nullopt;
  const std::string path = r.fieldPath(key);
  if (!v->is_array() || v->size() != 2) throwFieldValue(path, "must be a range [lo, hi]", *v);
  Range out{readFiniteNumber((*v)[0], path + "[0]"), readFiniteNumber((*v)[1], path + "[1]")};
  if (strict ? !(out.lo > min_lo) : !(out.lo >= min_lo))
    throwFieldValue(path + "[0]", std::string("must be ") + (strict ? "positive" : "non-negative"), (*v)[0]);
  if (out.lo > out.hi) throwFieldValue(path, "must be a range [lo, hi] with lo <= hi", *v);
  return out;
}

Json rangeJson(const std::optional<Range>& r) { return r ? Json{r->lo, r->hi} : Json(nullptr); }

}  // namespace

Perturbation perturbationFromJson(const Json& j, const std::string& path, PerturbationFamily family) {
  if (!j.is_object()) throwFieldValue(path, "must be an object of perturbations", j);
  JsonObjectReader r(j, path);
  Perturbation p;
  p.grasp_offset_mm = readDeviation(r, "grasp_offset_mm");
  p.observation_mm = readDeviation(r, "observation_mm");
  if (family == PerturbationFamily::kTabletop) {
    p.start_pose_mm = readDeviation(r, "start_pose_mm");
    p.base_pose_mm = readDeviation(r, "base_pose_mm");
    p.friction = readRange(r, "friction", 0, false);
    p.mass_scale = readRange(r, "mass_scale", 0, true);
  } else {
    for (const char* key : {"start_pose_mm", "base_pose_mm", "friction", "mass_scale"})
      if (j.contains(key))
        throwField(r.fieldPath(key), "not a lattice perturbation (the lattice takes grasp_offset_mm and observation_mm)");
  }
  r.finish();
  return p;
}

Perturbation readPerturbationFile(const std::string& path, PerturbationFamily family) {
  return perturbationFromJson(readJsonFile(path), path, family);
}

Json perturbationToJson(const Perturbation& p) {
  return Json{{"start_pose_mm", p.start_pose_mm},       {"grasp_offset_mm", p.grasp_offset_mm},
              {"base_pose_mm", p.base_pose_mm},         {"observation_mm", p.observation_mm},
              {"friction", rangeJson(p.friction)},      {"mass_scale", rangeJson(p.mass_scale)}};
}

Rng perturbationRng(std::uint64_t seed, PerturbationStream stream) {
  return Rng(deriveSeed(seed, static_cast<std::uint64_t>(stream)));
}

double standardNormal(Rng& rng) {
  const double u1 = 1.0 - uniform01(rng);  // (0, 1]: the log stays finite
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

Eigen::Vector2d normal2(Rng& rng, double std) {
  if (std == 0) return Eigen::Vector2d::Zero();
  const double x = standardNormal(rng);
  return Eigen::Vector2d(x, standardNormal(rng)) * std;
}

std::vector<StartDraw> drawStartOffsets(const tabletop::Instance& inst, double std_mm, Rng& rng) {
  const std::vector<tabletop::Disk>& disks = inst.disks();
  std::vector<StartDraw> out(disks.size());
  if (std_mm == 0) return out;
  std::vector<tabletop::Vec2> real;
  for (std::size_t i = 0; i < disks.size(); ++i) {
    const double r = disks[i].radius;
    const auto fits = [&](const tabletop::Vec2& p) {
      if (!tabletop::diskOnTable(inst.table(), p, r)) return false;
      for (std::size_t j = 0; j < disks.size(); ++j) {
        if (j == i) continue;
        const tabletop::Vec2& q = j < i ? real[j] : disks[j].start;
        if (tabletop::disksCollide(p, r, q, disks[j].radius)) return false;
      }
      return true;
    };
    StartDraw& d = out[i];
    d.kept_nominal = true;
    while (d.attempts < kStartPoseAttempts) {
      ++d.attempts;
      const Eigen::Vector2d offset = normal2(rng, std_mm) / 1000;
      if (fits(disks[i].start + offset)) {
        d.offset = offset;
        d.kept_nominal = false;
        break;
      }
    }
    real.push_back(disks[i].start + d.offset);
  }
  return out;
}

}  // namespace rearrange::sim
