#include "speech/audio.h"

#include <algorithm>
#include <string>
#include <system_error>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
#include <libavutil/dict.h>
#include <libavutil/error.h>
#include <libavutil/samplefmt.h>
#include <libswresample/swresample.h>
}

#include "rig/vocab/errors.h"
#include "speech/detail/av_error.h"

namespace fs = std::filesystem;

namespace oris::speech {
namespace {

using oris::detail::av_error;

// The FFmpeg objects of one decode, freed whatever happens.
struct Decoding {
    AVFormatContext* in = nullptr;
    AVCodecContext* dec = nullptr;
    SwrContext* swr = nullptr;
    AVPacket* pkt = nullptr;
    AVFrame* frame = nullptr;
    AVChannelLayout out_layout{};
    ~Decoding() {
        av_channel_layout_uninit(&out_layout);
        av_frame_free(&frame);
        av_packet_free(&pkt);
        swr_free(&swr);
        avcodec_free_context(&dec);
        avformat_close_input(&in);
    }
};

}  // namespace

DecodedAudio decode_audio(const fs::path& path, const AudioRequest& request) {
    const std::string name = path.string();
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw IoError(name + ": no such audio file");
    auto undecodable = [&](const std::string& why) {
        return InvalidInput(name + ": not an audio file FFmpeg can decode" + why);
    };
    auto fail = [&](int code, const std::string& what) {
        if (code < 0) throw undecodable(": " + what + ": " + av_error(code));
    };

    Decoding d;
    // headerless .raw is pocketsphinx's convention: 16 kHz mono 16-bit little-endian
    const AVInputFormat* format = nullptr;
    AVDictionary* options = nullptr;
    if (path.extension() == ".raw") {
        format = av_find_input_format("s16le");
        av_dict_set(&options, "sample_rate", "16000", 0);
        av_dict_set(&options, "ch_layout", "mono", 0);
    }
    // "file:" so FFmpeg takes the name as a file even when it contains a colon ("take:1.wav")
    // and never as another protocol ("concat:a.wav|b.wav")
    const std::string url = "file:" + fs::absolute(path).string();
    const int opened = avformat_open_input(&d.in, url.c_str(), format, &options);
    av_dict_free(&options);
    if (opened == AVERROR(EACCES) || opened == AVERROR(EIO))
        throw IoError(name + ": cannot read the audio file: " + av_error(opened));
    fail(opened, "cannot open");
    fail(avformat_find_stream_info(d.in, nullptr), "reading stream info");
    const AVCodec* codec = nullptr;
    const int si = av_find_best_stream(d.in, AVMEDIA_TYPE_AUDIO, -1, -1, &codec, 0);
    if (si < 0 || !codec) throw undecodable(" (no audio stream)");
    d.dec = avcodec_alloc_context3(codec);
    if (!d.dec) throw IoError(name + ": out of memory for the audio decoder");
    fail(avcodec_parameters_to_context(d.dec, d.in->streams[si]->codecpar), "decoder parameters");
    fail(avcodec_open2(d.dec, codec, nullptr), "opening the audio decoder");
    // a stream that names no layout gets the usual one for its channel count, as ffmpeg guesses
    if (d.dec->ch_layout.order == AV_CHANNEL_ORDER_UNSPEC) {
        const int n = d.dec->ch_layout.nb_channels;
        av_channel_layout_uninit(&d.dec->ch_layout);
        av_channel_layout_default(&d.dec->ch_layout, n);
    }

    DecodedAudio out;
    const int own_channels = std::max(1, d.dec->ch_layout.nb_channels);
    out.channels = request.channels > 0 ? request.channels
                   : request.max_channels > 0 ? std::min(own_channels, request.max_channels)
                                              : own_channels;
    out.sample_rate = request.sample_rate > 0 ? request.sample_rate : d.dec->sample_rate;
    if (out.sample_rate <= 0) throw undecodable(" (the audio stream has no sample rate)");
    if (out.channels == own_channels)
        fail(av_channel_layout_copy(&d.out_layout, &d.dec->ch_layout), "channel layout");
    else
        av_channel_layout_default(&d.out_layout, out.channels);
    const bool int16 = request.format == SampleFormat::Int16;
    const AVSampleFormat out_format = int16 ? AV_SAMPLE_FMT_S16 : AV_SAMPLE_FMT_FLT;
    // libswresample with its defaults, as the ffmpeg program's aresample filter
    fail(swr_alloc_set_opts2(&d.swr, &d.out_layout, out_format, out.sample_rate,
                             &d.dec->ch_layout, d.dec->sample_fmt, d.dec->sample_rate, 0, nullptr),
         "resampler");
    fail(swr_init(d.swr), "resampler");
    d.pkt = av_packet_alloc();
    d.frame = av_frame_alloc();
    if (!d.pkt || !d.frame) throw IoError(name + ": out of memory for decoding");

    std::vector<std::uint8_t> buf;
    const std::size_t bytes_per_frame =
        static_cast<std::size_t>(out.channels) * (int16 ? sizeof(std::int16_t) : sizeof(float));
    auto convert = [&](const AVFrame* f) {  // nullptr: flush the resampler
        const int in_n = f ? f->nb_samples : 0;
        const int max_out = swr_get_out_samples(d.swr, in_n);
        if (max_out <= 0) return;
        buf.resize(static_cast<std::size_t>(max_out) * bytes_per_frame);
        std::uint8_t* dst[1] = {buf.data()};
        const int got = swr_convert(d.swr, dst, max_out,
                                    f ? const_cast<const std::uint8_t**>(f->extended_data) : nullptr,
                                    in_n);
        fail(got, "resampling");
        const std::size_t n = static_cast<std::size_t>(got) * static_cast<std::size_t>(out.channels);
        if (int16) {
            const auto* s = reinterpret_cast<const std::int16_t*>(buf.data());
            out.int16.insert(out.int16.end(), s, s + n);
        } else {
            const auto* s = reinterpret_cast<const float*>(buf.data());
            out.floats.insert(out.floats.end(), s, s + n);
        }
    };
    auto receive_all = [&] {
        while (true) {
            const int r = avcodec_receive_frame(d.dec, d.frame);
            if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
            fail(r, "decoding");
            convert(d.frame);
            av_frame_unref(d.frame);
        }
    };
    int r = 0;
    while ((r = av_read_frame(d.in, d.pkt)) >= 0) {
        if (d.pkt->stream_index == si) {
            const int sent = avcodec_send_packet(d.dec, d.pkt);
            // a damaged packet is skipped, as the ffmpeg program does
            if (sent < 0 && sent != AVERROR_INVALIDDATA) fail(sent, "decoding");
            receive_all();
        }
        av_packet_unref(d.pkt);
    }
    if (r != AVERROR_EOF) fail(r, "reading");
    avcodec_send_packet(d.dec, nullptr);
    receive_all();
    convert(nullptr);
    if (out.int16.empty() && out.floats.empty()) throw undecodable(" (no audio samples)");
    return out;
}

}  // namespace oris::speech
