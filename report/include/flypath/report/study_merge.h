#pragma once
// Merging a study's shards (`flypath study --merge`): the partial study.json files that
// `--shard I/K` runs write, checked to be every shard of one study, as one record to finish
// (study_plan.h).
#include <string>
#include <vector>

#include "flypath/core/expected.h"
#include "flypath/core/settings.h"
#include "flypath/report/study.h"

namespace flypath {

// The shards named (each a study.json, or a folder holding one) as one record: every seed of
// every group once, sorted by seed, as shard 0/1. Shards of another study, a shard given twice
// or missing, and a seed planned twice or never are bad input naming the file or the seed.
Expected<StudyRecord> mergeStudyShards(const std::vector<std::string>& names);

// The settings of the scene a record names: its scene file, or the model's fitted scene.
Expected<SceneSettings> settingsForReference(const SceneReference& reference);

}  // namespace flypath
