/// @file
/// The crossing family of the action set (action_set.h's file comment: prep, lead and trail step over a bar): its
/// poses, the apex levels each swings at, its pairing rule and its parameters' scaling and validation. ActionSet
/// enumerates and pairs its actions through these.
///
/// The crossing module owns the family's rules at each layer that meets it:
/// - crossing_family.h (this file): the action set's family, its poses, apexes, pairing and parameters;
/// - crossing_contexts.h: the swept-volume builder's contexts of the family (the prep and lead whole-swing volumes);
/// - crossing_rules.h: the family as the planner asks it (StepChecker::crossingRules());
/// - crossing_search.h: the planner's extension that strings a prep, a lead and a trail over a bar.
#pragma once

#include <string>
#include <vector>

#include "replan_core/action_set/action_set.h"

namespace replan {

/// Appends the lead and trail poses (apex levels from cross_apex_min up) and the prep poses of `params` whose soles
/// keep the clearance, with their kinds. Nothing when !params.crossing.
void appendCrossingPoses(const RobotConfig& config, const ActionSetParameters& params, std::vector<Pose2D>* poses,
                         std::vector<ActionKind>* kinds);
/// Does a pose of family `kind` take apex level `level`? Every level for a regular pose; a prep swings low like the
/// regular step it is; the lead and trail swing at the crossing apexes.
bool takesApexLevel(ActionKind kind, int level, const ActionSetParameters& params);
/// The pairing rule (ActionSet::canFollow): each crossing action follows only the one before it, forward regular steps
/// follow a trail, a prep follows a regular step landed within the crossing rule's box.
bool crossingFollows(const ActionSet& set, int previous, int action);
/// The rule a prep action's previous landing obeys (ActionSetParameters::crossingRule).
CrossingRule crossingRuleOf(const ActionSetParameters& params);
/// Scales the crossing family's lengths by `k` and its apex by min(1, k), and moves the lead landings by the
/// difference between `sole_length` (m; 0: none) and hrp2c's, keeping the gap they leave between the soles
/// (ActionSetParameters::forRobot).
void scaleCrossingParameters(double k, double sole_length, ActionSetParameters* params);
/// The crossing parameters' part of ActionSetParameters::validate (the grid's already valid).
bool validateCrossingParameters(const ActionSetParameters& params, std::string* error);

}  // namespace replan
