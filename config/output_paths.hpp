// Output paths checked before any work is done: a folder that cannot be created or a file that
// cannot be written is bad input (InputError naming the option, exit 2), found in a second
// rather than after hours of simulation.
#pragma once

#include <filesystem>
#include <string>

namespace clogmap::config {

// A folder that files will be written into: created if missing (with its parents) and
// write-tested with a probe file that is removed again.
void prepare_output_directory(const std::string& option, const std::filesystem::path& dir);

// A file that will be written (atomically, through `path` + ".tmp"): its folder is prepared
// as above and the temporary name is write-tested. A path naming a folder is refused.
void prepare_output_file(const std::string& option, const std::filesystem::path& path);

}  // namespace clogmap::config
