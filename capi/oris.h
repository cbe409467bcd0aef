/* oris.h: the C interface of oris (rig loading, posing, lip measurement, viseme library lookup
 * and the streaming animator), for C programs and any language with a C FFI (Python ctypes:
 * samples/python/). Opaque handles; every call that can fail returns an oris_status and leaves
 * the message in oris_last_error() (per thread); no C++ exception crosses this interface.
 * Arrays are the caller's: contractions are ORIS_ACTUATOR_COUNT doubles by actuator id
 * (oris_actuator_name), vertices 3 doubles (x, y, z in mm) a vertex. */
#ifndef ORIS_H
#define ORIS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define ORIS_ACTUATOR_COUNT 26
#define ORIS_LIP_DIMENSION_COUNT 10
/* The channels that are not muscles, in this order: blink_l, blink_r, cheek_raise_l,
 * cheek_raise_r, lip_tuck (the face's), tongue_tip_up, tongue_dental, tongue_back_up, tongue_low
 * (the tongue's): the names of the glTF targets and curves columns oris writes for them. */
#define ORIS_CHANNEL_COUNT 9

typedef enum oris_status {
    ORIS_OK = 0,
    ORIS_INVALID_INPUT = 1,    /* bad content: an unknown name, a value out of range, a bad file field */
    ORIS_IO_ERROR = 2,         /* a file that cannot be read or parsed */
    ORIS_INVALID_ARGUMENT = 3, /* a null handle or pointer, an array too small */
    ORIS_OUT_OF_MEMORY = 4,
    ORIS_INTERNAL = 5          /* a bug: please report the message */
} oris_status;

typedef struct oris_face oris_face;       /* a rig with its rest mesh, ready to pose */
typedef struct oris_library oris_library; /* a viseme library */
typedef struct oris_stream oris_stream;   /* a streaming animator */

/* "0.2.0" */
const char* oris_version(void);
/* The message of the last failed call on this thread ("" if none). Valid until the next call. */
const char* oris_last_error(void);

/* ---- names ---------------------------------------------------------------------------- */
const char* oris_actuator_name(int id);      /* NULL outside 0 .. ORIS_ACTUATOR_COUNT - 1 */
int oris_actuator_index(const char* name);   /* -1 if unknown */
const char* oris_lip_dimension_name(int i);  /* width, openness, outer_height, ... */
int oris_viseme_index(const char* dectalk_code); /* 0 .. 55, -1 if unknown */
int oris_emotion_index(const char* name);    /* sadness fear contempt surprise happiness anger */
const char* oris_channel_name(int i);        /* NULL outside 0 .. ORIS_CHANNEL_COUNT - 1 */
int oris_channel_index(const char* name);    /* -1 if unknown */

/* ---- faces ------------------------------------------------------------------------------ */
/* Loads a rig file (oris rig place) and its mesh (path relative to the rig file). */
oris_status oris_face_load(const char* rig_path, oris_face** out);
void oris_face_free(oris_face* face);
size_t oris_face_vertex_count(const oris_face* face);
/* Posed vertices (contractions clamped to each actuator's range): 3 * vertex_count doubles. */
oris_status oris_face_pose(const oris_face* face, const double* contractions, double* vertices, size_t capacity);
/* Posed with the face's channels too: `channels` is ORIS_CHANNEL_COUNT doubles (or NULL: none),
 * each clamped to its range; the eyelid, cheek and lip-tuck channels move the face (made without
 * the teeth: the tuck stops at an estimate of them), the tongue's move no face vertex. */
oris_status oris_face_pose_channels(const oris_face* face, const double* contractions, const double* channels,
                                    double* vertices, size_t capacity);
/* Lip dimensions in mm of the face posed by `contractions` (ORIS_LIP_DIMENSION_COUNT doubles). */
oris_status oris_face_measure(const oris_face* face, const double* contractions, double* lips_mm);

/* ---- libraries ---------------------------------------------------------------------------- */
oris_status oris_library_load(const char* path, oris_library** out);
void oris_library_free(oris_library* library);
/* The posture of viseme `code` (0 = rest) with an emotion (NULL or "" for none) at `weight`,
 * speech weight w_V, clamped to the face's ranges: the paper's Figure 6. */
oris_status oris_library_posture(const oris_library* library, const oris_face* face, int code,
                                 const char* emotion, double emotion_weight, double speech_weight,
                                 double* contractions);

/* ---- the streaming animator -------------------------------------------------------------- */
typedef enum oris_mode { ORIS_INTERPOLATE = 0, ORIS_COARTICULATE = 1, ORIS_DYNAMICS = 2 } oris_mode;
typedef struct oris_stream_options {
    oris_mode mode;    /* default ORIS_INTERPOLATE */
    int cubic;         /* interpolation: 1 monotone cubic (default), 0 linear */
    double fps;        /* frame grid of the dynamics and the closure plateau; default 30 */
    double speech_weight; /* w_V, default 1 */
    int blinks;        /* 1 spontaneous blinks in the channels (default), 0 none */
} oris_stream_options;
void oris_stream_options_default(oris_stream_options* options);
/* `face` may be NULL (clamps [0, 1]); otherwise its clamp ranges bound the contractions. */
oris_status oris_stream_new(const oris_library* library, const oris_face* face,
                            const oris_stream_options* options, oris_stream** out);
void oris_stream_free(oris_stream* stream);
/* A phone (ARPAbet, else a DECtalk code) from start to end; end < 0: open until the next phone. */
oris_status oris_stream_push_phone(oris_stream* stream, double start_s, double end_s, const char* phone);
oris_status oris_stream_push_emotion(oris_stream* stream, double t, const char* emotion, double weight);
/* No phone will start before t. */
oris_status oris_stream_advance(oris_stream* stream, double t);
/* The end; an open phone ends at end_s (< 0: at its start). */
oris_status oris_stream_finish(oris_stream* stream, double end_s);
/* Pulls at t <= this equal the whole-transcript animator; -inf before, +inf after finish. */
double oris_stream_final_until(const oris_stream* stream);
oris_status oris_stream_contractions(oris_stream* stream, double t, double* contractions);
/* Morph-target names of a table: "oculus" (viseme_sil ... viseme_U) or "dectalk". */
int oris_morph_count(const char* table);                 /* -1 for an unknown table */
const char* oris_morph_name(const char* table, int i);   /* NULL outside the table */
oris_status oris_stream_weights(oris_stream* stream, double t, const char* table, double* weights, size_t capacity);
oris_status oris_stream_pose(oris_stream* stream, const oris_face* face, double t, double* vertices, size_t capacity);
/* The channels at t (ORIS_CHANNEL_COUNT doubles, oris_channel_name order): the mood's eyelids and
 * cheeks with the blinks, the phones' lip tuck and tongue postures, as `oris animate` writes them. */
oris_status oris_stream_channels(oris_stream* stream, double t, double* channels, size_t capacity);
/* Channel pulls at t <= this are final (the tongue and tuck need three phone middles after t). */
double oris_stream_channels_final_until(const oris_stream* stream);

#ifdef __cplusplus
}
#endif
#endif /* ORIS_H */
