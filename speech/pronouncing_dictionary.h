#pragma once
//! \file The CMU-format pronouncing dictionary (`word  PH1 PH2 ...`, variants `word(2)`), e.g. the
//! one Debian's pocketsphinx-en-us ships: the one dictionary that alignment, capture transcripts
//! and word-level animation all read.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace oris::speech {

//! Where Debian's pocketsphinx-en-us installs the CMU dictionary.
inline constexpr const char* kDefaultDictionaryPath =
    "/usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict";

//! Whether phones keep the dictionary's stress digits ("AH0") or are given plain ("ah").
enum class Stress { Keep, Drop };

class PronouncingDictionary {
public:
    //! Reads a dictionary; ';;;' lines are comments, `#` ends a line. Every phone must be ARPAbet
    //! (optionally with a stress digit). \throw oris::IoError when the file cannot be read;
    //! oris::InvalidInput naming file and line of an entry with no phone or an unknown phone.
    static PronouncingDictionary read(const std::filesystem::path& path);
    //! The default dictionary (kDefaultDictionaryPath), read once. \throw as read().
    static const PronouncingDictionary& cmu();

    //! The first pronunciation of `word` (case-insensitive; surrounding punctuation other than
    //! apostrophes ignored), or nullopt. Keep: the phones as written ("AH0"); Drop: lower case
    //! without stress ("ah").
    std::optional<std::vector<std::string>> lookup(std::string_view word,
                                                   Stress stress = Stress::Keep) const;
    //! Every pronunciation of `word`, the first one first, then `word(2)`, ... in file order;
    //! pronunciations that are the same once written in the chosen form are given once. Empty when
    //! the word is not in the dictionary.
    std::vector<std::vector<std::string>> pronunciations(std::string_view word,
                                                         Stress stress = Stress::Keep) const;
    //! Number of distinct words.
    std::size_t size() const { return entries_.size(); }

private:
    //! word -> pronunciations as written, the first one first
    std::unordered_map<std::string, std::vector<std::vector<std::string>>> entries_;
};

}  // namespace oris::speech
