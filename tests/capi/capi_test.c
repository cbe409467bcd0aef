/* The C interface (capi/oris.h) called from C: handles, error codes and messages, posing, lip
 * measurement, library postures and the streaming animator. usage: capi_test SAMPLES_DIR */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "oris.h"

#define CHECK(c)                                                                                \
    do {                                                                                        \
        if (!(c)) {                                                                             \
            fprintf(stderr, "%s:%d: check failed: %s (last error: %s)\n", __FILE__, __LINE__, #c, \
                    oris_last_error());                                                         \
            return 1;                                                                           \
        }                                                                                       \
    } while (0)

/* the C interface returns what the C++ computes: the same numbers */
#define SAME_TOL 1e-12

int main(int argc, char** argv) {
    char rig[1024], lib[1024];
    oris_face* face = NULL;
    oris_library* library = NULL;
    oris_stream* stream = NULL;
    double rest[ORIS_ACTUATOR_COUNT] = {0}, aa[ORIS_ACTUATOR_COUNT], c[ORIS_ACTUATOR_COUNT];
    double lips_rest[ORIS_LIP_DIMENSION_COUNT], lips_aa[ORIS_LIP_DIMENSION_COUNT];
    double w[64], small[3], ch[ORIS_CHANNEL_COUNT];
    int blinks;
    double* posed;
    double* via_face;
    size_t n, i;
    int openness, k;
    oris_stream_options o;

    if (argc < 2) return fprintf(stderr, "usage: capi_test SAMPLES_DIR\n"), 2;
    snprintf(rig, sizeof rig, "%s/makehuman/rig.json", argv[1]);
    snprintf(lib, sizeof lib, "%s/makehuman/starter_library.json", argv[1]);

    CHECK(strcmp(oris_version(), "0.2.0") == 0);
    CHECK(oris_actuator_index("jaw") == 0 && strcmp(oris_actuator_name(1), "orbicularis_oris") == 0);
    CHECK(oris_actuator_name(26) == NULL && oris_actuator_index("nose") == -1);
    CHECK(oris_viseme_index("aa") == 6 && oris_emotion_index("anger") == 5);

    /* errors: a code, a message naming the file, no handle */
    CHECK(oris_face_load("/nonexistent/rig.json", &face) == ORIS_IO_ERROR);
    CHECK(face == NULL && strstr(oris_last_error(), "/nonexistent/rig.json") != NULL);
    CHECK(oris_face_load(NULL, &face) == ORIS_INVALID_ARGUMENT);
    CHECK(oris_library_load(rig, &library) == ORIS_INVALID_INPUT || library == NULL);

    CHECK(oris_face_load(rig, &face) == ORIS_OK && face != NULL);
    CHECK(strcmp(oris_last_error(), "") == 0);
    CHECK(oris_library_load(lib, &library) == ORIS_OK);
    n = oris_face_vertex_count(face);
    CHECK(n > 1000);

    /* a viseme's posture opens the mouth */
    CHECK(oris_library_posture(library, face, oris_viseme_index("aa"), NULL, 0, 1, aa) == ORIS_OK);
    CHECK(oris_library_posture(library, face, 99, NULL, 0, 1, aa) == ORIS_INVALID_INPUT);
    CHECK(oris_library_posture(library, face, 6, "glee", 0.5, 1, c) == ORIS_INVALID_INPUT);
    CHECK(strstr(oris_last_error(), "glee") != NULL);
    CHECK(oris_library_posture(library, face, 6, NULL, 0, 1, aa) == ORIS_OK);
    CHECK(oris_face_measure(face, rest, lips_rest) == ORIS_OK);
    CHECK(oris_face_measure(face, aa, lips_aa) == ORIS_OK);
    openness = 1;
    CHECK(strcmp(oris_lip_dimension_name(openness), "openness") == 0);
    CHECK(lips_aa[openness] > lips_rest[openness] + 3.0);
    CHECK(fabs(lips_rest[0] - 53.4) < 0.5); /* README: MakeHuman rest width 53.4 mm */

    posed = malloc(3 * n * sizeof *posed);
    via_face = malloc(3 * n * sizeof *via_face);
    CHECK(posed && via_face);
    CHECK(oris_face_pose(face, aa, small, 3) == ORIS_INVALID_ARGUMENT);
    CHECK(oris_face_pose(face, aa, via_face, 3 * n) == ORIS_OK);

    /* the streaming animator: "hello" in ARPAbet, an emotion, bad events refused */
    oris_stream_options_default(&o);
    CHECK(o.fps == 30 && o.cubic == 1);
    CHECK(oris_stream_new(library, face, &o, &stream) == ORIS_OK);
    CHECK(oris_stream_push_phone(stream, 0.00, 0.10, "sil") == ORIS_OK);
    CHECK(oris_stream_push_phone(stream, 0.10, 0.18, "HH") == ORIS_OK);
    CHECK(oris_stream_push_phone(stream, 0.18, 0.30, "AH0") == ORIS_OK);
    CHECK(oris_stream_push_phone(stream, 0.30, 0.40, "L") == ORIS_OK);
    CHECK(oris_stream_push_phone(stream, 0.35, 0.50, "OW") == ORIS_INVALID_INPUT);
    CHECK(strstr(oris_last_error(), "overlaps") != NULL);
    CHECK(oris_stream_push_phone(stream, 0.40, 0.60, "XYZ") == ORIS_INVALID_INPUT);
    CHECK(oris_stream_push_phone(stream, 0.40, -1, "OW1") == ORIS_OK); /* open */
    CHECK(oris_stream_push_emotion(stream, 0.0, "happiness", 0.4) == ORIS_OK);
    CHECK(oris_stream_final_until(stream) < 0.6);
    CHECK(oris_stream_finish(stream, 0.6) == ORIS_OK);
    CHECK(isinf(oris_stream_final_until(stream)));

    CHECK(oris_morph_count("oculus") == 15 && oris_morph_count("arkit") == -1);
    CHECK(strcmp(oris_morph_name("oculus", 10), "viseme_aa") == 0);
    CHECK(oris_stream_weights(stream, 0.24, "oculus", w, 15) == ORIS_OK);
    CHECK(w[10] > 0.5); /* AH0 is ax: the aa class */
    CHECK(oris_stream_weights(stream, 0.24, "oculus", w, 5) == ORIS_INVALID_ARGUMENT);
    CHECK(oris_stream_weights(stream, 0.24, "dectalk", w, 64) == ORIS_OK);

    /* posed vertices of the stream are the face posed by the stream's contractions */
    CHECK(oris_stream_contractions(stream, 0.5, c) == ORIS_OK);
    CHECK(oris_stream_pose(stream, face, 0.5, posed, 3 * n) == ORIS_OK);
    CHECK(oris_face_pose(face, c, via_face, 3 * n) == ORIS_OK);
    for (i = 0; i < 3 * n; ++i) CHECK(fabs(posed[i] - via_face[i]) <= SAME_TOL);
    for (k = 0; k < ORIS_ACTUATOR_COUNT; ++k) CHECK(c[k] >= 0 && c[k] <= 1);

    CHECK(oris_stream_contractions(NULL, 0.5, c) == ORIS_INVALID_ARGUMENT);
    oris_stream_free(stream);

    /* the channels that are not muscles: names, a stream's blinks, smile, lip tuck and tongue,
     * and the face posed with them */
    CHECK(strcmp(oris_channel_name(0), "blink_l") == 0 && oris_channel_name(ORIS_CHANNEL_COUNT) == NULL);
    CHECK(oris_channel_index("lip_tuck") == 4 && oris_channel_index("tongue_low") == 8 &&
          oris_channel_index("jaw") == -1 && oris_channel_index(NULL) == -1);
    for (blinks = 1; blinks >= 0; --blinks) {
        double most_blink = 0;
        o.blinks = blinks;
        CHECK(oris_stream_new(library, face, &o, &stream) == ORIS_OK);
        CHECK(oris_stream_push_emotion(stream, 0.0, "happiness", 1.0) == ORIS_OK);
        CHECK(oris_stream_push_phone(stream, 0.0, 0.2, "sil") == ORIS_OK);
        CHECK(oris_stream_push_phone(stream, 0.2, 0.4, "F") == ORIS_OK);
        CHECK(oris_stream_push_phone(stream, 0.4, 0.6, "AA1") == ORIS_OK);
        CHECK(oris_stream_push_phone(stream, 0.6, 0.8, "TH") == ORIS_OK);
        CHECK(oris_stream_push_phone(stream, 0.8, 6.0, "sil") == ORIS_OK);
        CHECK(oris_stream_channels_final_until(stream) <= oris_stream_final_until(stream));
        CHECK(oris_stream_finish(stream, -1) == ORIS_OK);
        CHECK(isinf(oris_stream_channels_final_until(stream)));
        for (i = 0; i < 180; ++i) {
            CHECK(oris_stream_channels(stream, i / 30.0, ch, ORIS_CHANNEL_COUNT) == ORIS_OK);
            if (ch[0] > most_blink) most_blink = ch[0];
        }
        CHECK(blinks ? most_blink > 0.99 : most_blink == 0);
        CHECK(oris_stream_channels(stream, 0.3, ch, ORIS_CHANNEL_COUNT) == ORIS_OK);
        CHECK(fabs(ch[oris_channel_index("lip_tuck")] - 1) < SAME_TOL);
        CHECK(ch[oris_channel_index("cheek_raise_l")] > 0.5);
        CHECK(oris_stream_channels(stream, 0.7, ch, ORIS_CHANNEL_COUNT) == ORIS_OK);
        CHECK(fabs(ch[oris_channel_index("tongue_dental")] - 1) < SAME_TOL);
        CHECK(oris_stream_channels(stream, 0.7, ch, 3) == ORIS_INVALID_ARGUMENT);
        CHECK(oris_stream_channels(NULL, 0.7, ch, ORIS_CHANNEL_COUNT) == ORIS_INVALID_ARGUMENT);
        oris_stream_free(stream);
    }
    /* no channels (NULL or all 0) is oris_face_pose; the lip tuck moves the lower lip */
    CHECK(oris_face_pose(face, rest, via_face, 3 * n) == ORIS_OK);
    CHECK(oris_face_pose_channels(face, rest, NULL, posed, 3 * n) == ORIS_OK);
    for (i = 0; i < 3 * n; ++i) CHECK(posed[i] == via_face[i]);
    for (k = 0; k < ORIS_CHANNEL_COUNT; ++k) ch[k] = 0;
    ch[4] = 1;
    CHECK(oris_face_pose_channels(face, rest, ch, posed, 3 * n) == ORIS_OK);
    {
        double moved = 0;
        for (i = 0; i < 3 * n; ++i) moved = fmax(moved, fabs(posed[i] - via_face[i]));
        CHECK(moved > 0.5); /* mm */
    }
    ch[0] = NAN;
    CHECK(oris_face_pose_channels(face, rest, ch, posed, 3 * n) == ORIS_INVALID_INPUT);
    CHECK(strstr(oris_last_error(), "blink_l") != NULL);
    oris_library_free(library);
    oris_face_free(face);
    free(posed);
    free(via_face);
    printf("capi_test: ok (%zu vertices)\n", n);
    return 0;
}
