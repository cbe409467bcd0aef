#pragma once
//! \file Private: the cache folder of capture's models (the landmark model's flat copy, the face
//! detector's serialised form), so `oris capture` starts without rebuilding them: files under
//! $XDG_CACHE_HOME/oris, else ~/.cache/oris. Set ORIS_NO_MODEL_CACHE to neither read nor write it.

#include <filesystem>
#include <functional>
#include <ostream>

namespace oris::capture::detail {

//! The cache folder; empty when caching is off or there is no home.
std::filesystem::path model_cache_dir();

//! Writes `file` in the cache (creating the folder) through a name of this process's own,
//! renamed atomically, so processes starting together never write one file. A cache that
//! cannot be written is skipped silently (returns false): it is only a cache.
bool write_cache_file(const std::filesystem::path& file, const std::function<void(std::ostream&)>& writer);

}  // namespace oris::capture::detail
