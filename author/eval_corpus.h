#pragma once
//! \file `oris eval resynth`: leave-one-clip-out resynthesis. Every clip is mapped once (capture,
//! phone timings, key postures, author/corpus_build.h); for each clip a library is built from the
//! others' pooled targets, the clip's own phone timings are animated at its frame rate on the rig,
//! and the rig's lip openness and width are correlated with the tracked ones (Pearson r, and the
//! best r within +-max_lag frames), for the built library and, beside it, the starter library.

#include <optional>
#include <string>
#include <vector>

#include "author/corpus_build.h"
#include "library/viseme_library.h"
#include "rig/mouth_parts.h"
#include "rig/rig_io.h"

namespace oris::author {

//! Pearson correlation of two equally long series; nullopt when shorter than 3 or either is
//! constant.
std::optional<double> pearson(const std::vector<double>& a, const std::vector<double>& b);

//! The best Pearson r of a against b shifted by -max_lag..max_lag samples (b[i + lag] with a[i]);
//! `lag` receives the shift.
std::optional<double> best_lagged_pearson(const std::vector<double>& a, const std::vector<double>& b, int max_lag,
                                          int* lag = nullptr);

//! One library's agreement with one clip.
struct ResynthScore {
    std::optional<double> openness_r, openness_r_lag, width_r, width_r_lag;
    int openness_lag = 0, width_lag = 0;
};

//! The compared frames of one clip, in order: what its scores correlate (`oris eval resynth
//! --json`, "series"), so that any part of a clip (its pauses, its closed frames) can be scored
//! apart from the others.
struct ResynthSeries {
    std::vector<int> frame;                //!< the track's frame index
    std::vector<double> time_s;
    std::vector<std::string> phone;        //!< the phone label the frame falls in ("" none)
    std::vector<bool> pause;               //!< in a pause (speech::is_pause_label) or in no phone
    std::vector<double> real_openness_mm;  //!< tracked
    std::vector<double> built_openness_mm, starter_openness_mm;  //!< the rig animated with each
};

struct ResynthClip {
    std::string clip;
    int frames = 0;       //!< valid frames compared
    ResynthScore built, starter;
    ResynthSeries series;  //!< the openness series the scores correlate
    std::string status;   //!< "used" or why the clip was left out
    std::vector<speech::TimedLabel> phones;  //!< the clip's phone timings, as animated
};

//! Which clips each clip's library is built from. `Others` is the evaluation (leave one clip
//! out); `All` (the clip's own key postures pooled with the others') and `Own` (only the clip's
//! own, the rest filled) are diagnostics: how far the library's content, rather than the phone
//! timings and the animation, limits the agreement. `Own` is the best a library of the talker
//! can do for that clip with its timings.
enum class ResynthLibrary { Others, All, Own };
//! "others", "all", "own". \throw oris::InvalidInput otherwise.
ResynthLibrary parse_resynth_library(const std::string& text);

struct ResynthOptions {
    CorpusOptions corpus;  //!< corpus.build.base: the starter (compared, and for filling)
    int max_lag = 2;       //!< frames
    ResynthLibrary library = ResynthLibrary::Others;
    //! Compare only the frames inside the speech (from the first non-silence phone's start to the
    //! last one's end): in the pauses the rig rests whatever the talker does (a breath with the
    //! lips apart, a smile), which no phone timing carries.
    bool speech_only = false;
};

struct ResynthReport {
    std::vector<ResynthClip> clips;
    ResynthScore mean_built, mean_starter;  //!< over the clips with a value
};

//! Leave-one-out over `clips` (at least 2 usable). \throw oris::InvalidInput without a starter or
//! with fewer than 2 usable clips.
ResynthReport evaluate_resynthesis(const rig::RiggedFace& face,
                                   const std::vector<ClipSpec>& clips,
                                   const ResynthOptions& options);

//! The paper's identification test, automated (`oris eval identify`, docs/model.md 12.2): for
//! each viseme of the eight perceptual classes of Table 2 (speech/phone_table.h), a
//! silence-viseme-silence stimulus (300 ms, 200 ms, 300 ms) is animated with the library on the
//! rig; a machine observer reads it at the viseme's key and answers the class whose centroid,
//! measured on the real clips' key postures of that class, is nearest. Its features: the lip
//! dimensions width, openness and outer height (normalised, docs/model.md 0.3) and, with
//! `appearance`, the mouth's look (author/mouth_appearance.h: the dark cavity's area inside the
//! outer lip contour, per face scale squared, as the change from the face's closed neutral mouth)
//! on the video's mouth crops and on a render of the rig framed the same way. Each feature is divided by the real key postures' within-class spread
//! (1.4826 x MAD, pooled over the classes). The observer is measured on the real key postures
//! too (leave one clip out: each clip's against the centroids of the other clips'): how well it
//! reads the real talker, the ceiling of what the rig can be scored at.
struct IdentifyOptions {
    bool appearance = true;                   //!< add the mouth-crop appearance feature (cavity)
    std::optional<rig::MouthParts> parts;     //!< teeth, gums, tongue drawn in the rig's renders
    int crop_size = 96;                       //!< pixels of the real and rendered mouth crops
};

struct IdentifyReport {
    std::vector<std::string> classes;              //!< "p b m", "w", ... (Table 2 order a-h)
    std::vector<std::string> features;             //!< the observer's features, by name
    std::vector<std::vector<double>> rates;        //!< [presented][response], rows sum to 1
    std::vector<int> stimuli;                      //!< per class
    std::vector<int> real_samples;                 //!< real key postures behind each centroid
    std::vector<std::vector<double>> centroids;    //!< per class, per feature (empty: no samples)
    std::vector<double> spread;                    //!< per feature
    std::vector<double> correct;                   //!< per class: rates[i][i]
    double mean_correct = 0;
    //! The same over the observed stimuli only (Answer::observed): per class (empty: the class
    //! has none) and the mean over the classes that have some.
    std::vector<std::optional<double>> correct_observed;
    double mean_correct_observed = 0;
    //! The observer on the real key postures, leave one clip out: per class and mean (classes
    //! no other clip shows are left out of the mean).
    std::vector<std::optional<double>> real_correct;
    double real_mean_correct = 0;
    //! Per stimulus: code, presented class index, answered class index, its features, and
    //! whether the corpus holds real key postures of its viseme (false: the library's entry was
    //! filled from its lip class or the starter, so the stimulus shows no observation of it).
    struct Answer {
        std::string code;
        int presented = 0, answered = -1;
        std::vector<double> features;
        bool observed = false;
        LipDimensions dims;  //!< every normalised lip dimension of the stimulus (diagnostics)
    };
    std::vector<Answer> answers;
    //! Per real key posture behind the centroids: its phone label, clip, frame, class, features,
    //! and every normalised lip dimension the track gives it (diagnostics).
    struct RealSample {
        std::string label, clip;
        int frame = 0, cls = 0;
        std::vector<double> features;
        LipDimensions dims;
    };
    std::vector<RealSample> real;
};

//! The observer's answer: the index of the class whose centroid is nearest to `x`, each feature
//! in units of `spread`; classes with an empty centroid are skipped; -1 when none has one.
//! \pre every non-empty centroid, `x` and `spread` have the same size.
int nearest_centroid(const std::vector<std::vector<double>>& centroids, const std::vector<double>& spread,
                     const std::vector<double>& x);

//! The test of `lib` on `face` against centroids from `corpus` (its pooled real key postures
//! with their observations; with options.appearance, the clips' videos for the mouth crops).
//! Classes without real key postures get no centroid (they cannot be answered).
IdentifyReport evaluate_identification(const rig::RiggedFace& face,
                                       const library::VisemeLibrary& lib,
                                       const CorpusBuild& corpus,
                                       const IdentifyOptions& options = {});

}  // namespace oris::author
