// One libFuzzer target per reader (fuzz/readers.h): ORIS_FUZZ_READER names it. The input is
// written to a scratch file with the reader's extension and read as the commands read it; a
// reader that throws anything but a clear oris error naming the file aborts the run, as do the
// sanitizers.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "fuzz/readers.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    if (const auto* reader = oris::fuzz::find_reader(ORIS_FUZZ_READER)) oris::fuzz::warm_up(*reader);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const oris::fuzz::Reader* reader = oris::fuzz::find_reader(ORIS_FUZZ_READER);
    if (!reader) std::abort();
    struct Scratch {  // removed when the run ends normally
        std::filesystem::path path;
        ~Scratch() {
            std::error_code ignored;
            std::filesystem::remove(path, ignored);
        }
    };
    static const Scratch scratch{std::filesystem::temp_directory_path() /
                                 ("oris-fuzz-" + std::string(reader->name) + "-" + std::to_string(::getpid()) +
                                  std::string(reader->ext))};
    const auto& path = scratch.path;
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    }
    try {
        (void)oris::fuzz::feed(*reader, path);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "oris fuzz defect: %s\n", e.what());
        std::abort();
    }
    return 0;
}
