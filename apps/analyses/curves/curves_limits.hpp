// The `curves` product of a bounded robot (docs/limits.md, "Curves: `curves --limits`"): which
// cusps of the slice lie inside the joint limits (certified, apps/analyses/engine/cusp_limits),
// which labelled regions of the joint plane lie inside the box of the limits (the box's edges cut
// the regions like the curves do, so a region lies on one side of them; its sample point is
// compared with the bounds exactly), the box drawn on the joint figure and the part of the pose
// torus whose legs leave the limits shaded on the pose figure (doubles: a picture).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "apps/analyses/curves/singular_curves.hpp"
#include "apps/analyses/engine/cusp_limits.hpp"
#include "apps/edges/io/json.hpp"
#include "apps/edges/plot/plot.hpp"
#include "kinematics/joint_limits.hpp"

namespace cuspidal {

// Whether limits restrict L2 or L3 (the joint plane's legs; L1 is the slice's).
bool limits_cut_joint_plane(const JointLimits& limits);

// The finite edges of the box of the L2 and L3 ranges inside the window W (L2a, L3a, L2b, L3b),
// for the region raster (RegionOptions::walls): the regions inside and outside the box are then
// different regions.
std::vector<std::array<double, 4>> limits_walls(const JointLimits& limits, const JointWindow& W);

// The region's sample point (its exact decimals) inside the closed ranges of L2 and L3.
bool region_within_limits(const JointLimits& limits, const RegionLabel& r);

// The cusps of *cusps against the limits (judge_limits); while one is undecided and the report is
// certified, the slice's cusps are recomputed at more digits (compute_cusps_within_limits), and
// *cusps is replaced by the last report computed.
LimitsJudgement judge_cusps_within(const Geometry& g, const mpq_class& L1, const std::string& L1_text,
                                   const CuspOptions& options, const JointLimits& limits, CuspReport* cusps);

// The box of the limits on a joint-space figure (an unbounded side drawn past the frame); the
// region labels outside it greyed.
void draw_joint_limits(plot::Figure& f, const JointLimits& limits);
// The poses of the slice L1 whose legs L2 or L3 leave the limits, shaded on the pose figure
// (the torus sampled on a grid of n x n cells; a picture, not a proof).
void shade_pose_limits(plot::Figure& f, const Geometry& g, const mpq_class& L1, const JointLimits& limits,
                       int n = 120);

// "limits", "cusps_within_limits" [{"cusp", "within": "inside" | "outside" | "undecided",
// "reason"}], "cusps_inside_limits", "cusps_within_limits_decided", "regions_inside_limits".
void write_cusps_limits_json(json::Writer& w, const JointLimits& limits, const LimitsJudgement& judgement,
                             const std::vector<RegionLabel>& regions);

}  // namespace cuspidal
