// Merging a study's shards into the record a whole study would have planned.
#include "flypath/report/study_merge.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "flypath/assets/scene_file.h"

namespace flypath {

namespace {

std::filesystem::path studyFileIn(const std::string& name) {
    const std::filesystem::path path(name);
    std::error_code ec;
    return std::filesystem::is_directory(path, ec) ? path / "study.json" : path;
}

Expected<StudyRecord> readShard(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) return Error::badInput(file.string() + ": cannot read the study file");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return studyRecordFromJson(text, file.string());
}

// What differs between `shard` and the first shard, "" when it belongs to the same study.
std::string differingField(const StudyRecord& shard, const StudyRecord& first) {
    if (shard.kind != first.kind) return "study";
    if (shard.paths != first.paths) return "paths";
    if (shard.firstSeed != first.firstSeed) return "first_seed";
    if (shard.shardCount != first.shardCount) return "shard.count";
    if (shard.scene.sceneFile != first.scene.sceneFile || shard.scene.model != first.scene.model ||
        shard.scene.environment != first.scene.environment)
        return "scene";
    if (shard.groups.size() != first.groups.size()) return "groups";
    return "";
}

std::string shardName(int index, int count) {
    return std::to_string(index) + "/" + std::to_string(count);
}

// Every shard index once, and in every group every seed once.
Status checkComplete(const StudyRecord& merged, const std::set<int>& indices) {
    if (int(indices.size()) != merged.shardCount) {
        std::string missing;
        for (int i = 0; i < merged.shardCount; ++i)
            if (!indices.count(i))
                missing += (missing.empty() ? "" : ", ") + shardName(i, merged.shardCount);
        return Error::badInput("--merge: shards missing: " + missing);
    }
    for (const StudyGroup& group : merged.groups) {
        for (int i = 0; i < merged.paths; ++i) {
            const std::uint64_t seed = merged.firstSeed + std::uint64_t(i);
            const auto count = std::count_if(group.plans.begin(), group.plans.end(),
                                             [seed](const StudyPlan& p) { return p.seed == seed; });
            if (count != 1)
                return Error::badInput("--merge: group " + group.name + " has seed " +
                                       std::to_string(seed) + " " + std::to_string(count) +
                                       " times, expected once");
        }
    }
    return Status::success();
}

}  // namespace

Expected<StudyRecord> mergeStudyShards(const std::vector<std::string>& names) {
    if (names.empty()) return Error::badInput("--merge: no shards given");
    std::vector<StudyRecord> shards;
    std::vector<std::string> files;
    for (const std::string& name : names) {
        const std::filesystem::path file = studyFileIn(name);
        Expected<StudyRecord> shard = readShard(file);
        if (!shard) return shard.error();
        shards.push_back(std::move(shard).value());
        files.push_back(file.string());
    }
    StudyRecord merged = shards.front();
    for (StudyGroup& group : merged.groups) group.plans.clear();
    std::set<int> indices;
    for (std::size_t s = 0; s < shards.size(); ++s) {
        const StudyRecord& shard = shards[s];
        auto notTheSameStudy = [&](const std::string& field) {
            return Error::badInput(files[s] + ": " + field + " differs from " + files[0] +
                                   ": not a shard of the same study");
        };
        if (const std::string field = differingField(shard, merged); !field.empty())
            return notTheSameStudy(field);
        if (!indices.insert(shard.shardIndex).second)
            return Error::badInput(files[s] + ": shard " +
                                   shardName(shard.shardIndex, shard.shardCount) + " given twice");
        for (std::size_t g = 0; g < shard.groups.size(); ++g) {
            if (shard.groups[g].name != merged.groups[g].name)
                return notTheSameStudy("groups[" + std::to_string(g) + "].name");
            for (const StudyPlan& plan : shard.groups[g].plans)
                merged.groups[g].plans.push_back(plan);
        }
    }
    for (StudyGroup& group : merged.groups)
        std::sort(group.plans.begin(), group.plans.end(),
                  [](const StudyPlan& a, const StudyPlan& b) { return a.seed < b.seed; });
    if (Status complete = checkComplete(merged, indices); !complete) return complete.error();
    merged.shardIndex = 0;
    merged.shardCount = 1;
    return merged;
}

Expected<SceneSettings> settingsForReference(const SceneReference& reference) {
    if (reference.isModel()) {
        SceneSettings settings =
            sceneForModel(reference.model, reference.environment, reference.up);
        settings.subjects.front().lighting = reference.lighting;
        return settings;
    }
    return loadSceneFile(reference.sceneFile);
}

}  // namespace flypath
