// Sharded runs joined: the results.json files of shard runs as the one report the unsharded run
// would have written (docs/ci.md, "Sharding").
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace shadecheck {

// Results in id order, mutant runs summed, the exit code recomputed; throws InputError naming a
// file that lacks a field it reads, the same shard or run twice, a missing shard, shards of
// different counts or producers, or an interrupted shard.
nlohmann::json merge_results(const std::vector<std::string>& files);

}  // namespace shadecheck
