// The output folder of a command that prints its findings before it writes its files: made (or
// refused) first, so that an unusable --out is one error line with nothing printed before it.
#pragma once

#include <filesystem>
#include <string>

namespace feasiflow::apps {

// Creates out (and its parents) when absent. Throws InputError(out, "--out", …) when out is
// empty, is a file, or the file system refuses to create it. Returns out.
std::filesystem::path created_output_folder(const std::string& out);

}  // namespace feasiflow::apps
