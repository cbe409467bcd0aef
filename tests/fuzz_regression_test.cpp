// The fuzz regression inputs: every file in tests/data/fuzz/<reader>/ (the seeds, and each input
// a fuzz run found a crash, hang, leak, sanitizer report or unnamed error with) is fed to its
// reader (fuzz/readers.h) and must be read or refused with an oris error naming the file.

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "fuzz/readers.h"

namespace {

namespace fs = std::filesystem;

const fs::path kInputs = fs::path(ORIS_TEST_DATA_DIR) / "fuzz";

TEST(FuzzRegression, EveryFolderIsAReader) {
    for (const auto& d : fs::directory_iterator(kInputs)) {
        if (d.is_directory()) {
            EXPECT_NE(oris::fuzz::find_reader(d.path().filename().string()), nullptr) << d.path();
        }
    }
}

TEST(FuzzRegression, EveryKeptInputIsReadOrRefusedWithANamedError) {
    int inputs = 0, refused = 0;
    std::set<std::string> readers;
    for (const auto& d : fs::directory_iterator(kInputs)) {
        const auto* reader = oris::fuzz::find_reader(d.path().filename().string());
        if (!d.is_directory() || !reader) continue;
        for (const auto& f : fs::directory_iterator(d.path())) {
            SCOPED_TRACE(f.path().string());
            // The reader picks the format by extension: give each input its reader's.
            const fs::path copy = fs::temp_directory_path() /
                                  ("oris-fuzz-regression-" + f.path().stem().string() + std::string(reader->ext));
            fs::copy_file(f.path(), copy, fs::copy_options::overwrite_existing);
            try {
                refused += oris::fuzz::feed(*reader, copy) == oris::fuzz::Outcome::Refused;
            } catch (const std::exception& e) {
                ADD_FAILURE() << e.what();
            }
            fs::remove(copy);
            ++inputs;
            readers.insert(std::string(reader->name));
        }
    }
    EXPECT_GE(inputs, 10);
    std::cout << inputs << " inputs (" << refused << " refused) through " << readers.size() << " readers\n";
}

}  // namespace
