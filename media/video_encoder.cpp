#include "media/video_encoder.h"

#include <string>
#include <vector>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include "rig/vocab/errors.h"
#include "speech/audio.h"
#include "speech/detail/av_error.h"

namespace oris::media {
namespace {

using oris::detail::av_error;

void check(int ret, const std::string& what) {
    if (ret < 0) throw IoError(what + ": " + av_error(ret));
}

}  // namespace

struct VideoEncoder::Impl {
    std::string name;
    AVFormatContext* out = nullptr;
    AVCodecContext* venc = nullptr;
    AVStream* vstream = nullptr;
    AVFrame* vframe = nullptr;
    SwsContext* sws = nullptr;
    AVPacket* pkt = nullptr;
    int width = 0, height = 0, count = 0;
    bool finished = false;
    // audio
    AVCodecContext* aenc = nullptr;
    AVStream* astream = nullptr;
    //! the audio track: interleaved floats at the file's own rate, at most 2 channels
    std::optional<speech::DecodedAudio> audio;

    ~Impl() {
        if (out && !finished && (out->oformat->flags & AVFMT_NOFILE) == 0 && out->pb)
            avio_closep(&out->pb);
        avcodec_free_context(&venc);
        avcodec_free_context(&aenc);
        av_frame_free(&vframe);
        av_packet_free(&pkt);
        sws_freeContext(sws);
        if (out) avformat_free_context(out);
    }

    void drain(AVCodecContext* enc, AVStream* st) {
        while (true) {
            const int r = avcodec_receive_packet(enc, pkt);
            if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
            check(r, name + ": encoding");
            av_packet_rescale_ts(pkt, enc->time_base, st->time_base);
            pkt->stream_index = st->index;
            check(av_interleaved_write_frame(out, pkt), name + ": writing a packet");
        }
    }

    void open_audio_encoder() {
        const AVCodec* codec = avcodec_find_encoder(AV_CODEC_ID_AAC);
        if (!codec) throw IoError(name + ": FFmpeg has no AAC encoder");
        aenc = avcodec_alloc_context3(codec);
        aenc->sample_fmt = AV_SAMPLE_FMT_FLTP;
        aenc->bit_rate = 128000;
        aenc->sample_rate = audio->sample_rate;
        av_channel_layout_default(&aenc->ch_layout, audio->channels);
        aenc->time_base = AVRational{1, aenc->sample_rate};
        if (out->oformat->flags & AVFMT_GLOBALHEADER) aenc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
        check(avcodec_open2(aenc, codec, nullptr), name + ": opening the AAC encoder");
        astream = avformat_new_stream(out, nullptr);
        check(avcodec_parameters_from_context(astream->codecpar, aenc), name + ": audio stream");
        astream->time_base = aenc->time_base;
    }

    // Encodes the decoded audio in the encoder's frames (planar floats), the last one short.
    void mux_audio() {
        const std::vector<float>& samples = audio->floats;
        const int channels = audio->channels;
        const std::size_t total = audio->frames();
        AVFrame* frame = av_frame_alloc();
        struct FrameGuard {
            AVFrame** p;
            ~FrameGuard() { av_frame_free(p); }
        } frame_guard{&frame};
        const std::size_t frame_size =
            static_cast<std::size_t>(aenc->frame_size > 0 ? aenc->frame_size : 1024);
        for (std::size_t start = 0; start < total; start += frame_size) {
            const std::size_t n = std::min(frame_size, total - start);
            av_frame_unref(frame);
            frame->nb_samples = static_cast<int>(n);
            frame->format = aenc->sample_fmt;
            frame->sample_rate = aenc->sample_rate;
            check(av_channel_layout_copy(&frame->ch_layout, &aenc->ch_layout), name + ": layout");
            check(av_frame_get_buffer(frame, 0), name + ": audio buffer");
            for (int c = 0; c < channels; ++c) {
                auto* plane = reinterpret_cast<float*>(frame->extended_data[c]);
                for (std::size_t i = 0; i < n; ++i)
                    plane[i] = samples[(start + i) * static_cast<std::size_t>(channels) +
                                       static_cast<std::size_t>(c)];
            }
            frame->pts = static_cast<int64_t>(start);
            check(avcodec_send_frame(aenc, frame), name + ": encoding audio");
            drain(aenc, astream);
        }
        check(avcodec_send_frame(aenc, nullptr), name + ": flushing audio");
        drain(aenc, astream);
    }
};

VideoEncoder::VideoEncoder(const std::filesystem::path& path,
                           int width,
                           int height,
                           double fps,
                           const std::optional<std::filesystem::path>& audio)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    av_log_set_level(AV_LOG_ERROR);  // libx264 and the muxer are chatty at the default level
    m.name = path.string();
    m.width = width & ~1;
    m.height = height & ~1;
    if (m.width < 2 || m.height < 2) throw InvalidInput(m.name + ": frame too small for H.264");
    check(avformat_alloc_output_context2(&m.out, nullptr, "mp4", m.name.c_str()),
          m.name + ": MP4 muxer");
    const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
    if (!codec) codec = avcodec_find_encoder(AV_CODEC_ID_H264);
    if (!codec)
        throw IoError(m.name + ": FFmpeg has no H.264 encoder (install libavcodec with libx264)");
    m.venc = avcodec_alloc_context3(codec);
    m.venc->width = m.width;
    m.venc->height = m.height;
    const AVRational rate = av_d2q(fps, 100000);
    m.venc->time_base = av_inv_q(rate);
    m.venc->framerate = rate;
    m.venc->pix_fmt = AV_PIX_FMT_YUV420P;
    m.venc->gop_size = 2 * static_cast<int>(fps + 0.5);
    m.venc->max_b_frames = 2;
    if (m.out->oformat->flags & AVFMT_GLOBALHEADER) m.venc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    av_opt_set(m.venc->priv_data, "preset", "veryfast", 0);
    av_opt_set(m.venc->priv_data, "crf", "20", 0);
    check(avcodec_open2(m.venc, codec, nullptr), m.name + ": opening the H.264 encoder");
    m.vstream = avformat_new_stream(m.out, nullptr);
    check(avcodec_parameters_from_context(m.vstream->codecpar, m.venc), m.name + ": video stream");
    m.vstream->time_base = m.venc->time_base;
    m.vstream->avg_frame_rate = rate;
    if (audio) {
        // the whole track, decoded once by speech's decoder: the file's own rate, mono or stereo
        // (a file it cannot decode is an IoError of the encoder, as every FFmpeg failure here)
        try {
            m.audio = speech::decode_audio(
                *audio, {.max_channels = 2, .format = speech::SampleFormat::Float});
        } catch (const InvalidInput& e) {
            throw IoError(e.what());
        }
        m.open_audio_encoder();
    }
    check(avio_open(&m.out->pb, m.name.c_str(), AVIO_FLAG_WRITE),
          m.name + ": cannot open for writing");
    check(avformat_write_header(m.out, nullptr), m.name + ": writing the MP4 header");
    m.vframe = av_frame_alloc();
    m.vframe->format = m.venc->pix_fmt;
    m.vframe->width = m.width;
    m.vframe->height = m.height;
    check(av_frame_get_buffer(m.vframe, 0), m.name + ": frame buffer");
    m.pkt = av_packet_alloc();
}

VideoEncoder::~VideoEncoder() = default;

void VideoEncoder::add(const render::Image& img) {
    Impl& m = *impl_;
    if (img.width < m.width || img.height < m.height)
        throw InvalidInput(m.name + ": frame is " + std::to_string(img.width) + "x" +
                           std::to_string(img.height) + ", expected " + std::to_string(m.width) +
                           "x" + std::to_string(m.height));
    m.sws = sws_getCachedContext(m.sws,
                                 m.width,
                                 m.height,
                                 AV_PIX_FMT_RGB24,
                                 m.width,
                                 m.height,
                                 AV_PIX_FMT_YUV420P,
                                 SWS_BILINEAR,
                                 nullptr,
                                 nullptr,
                                 nullptr);
    if (!m.sws) throw IoError(m.name + ": no RGB to YUV converter");
    check(av_frame_make_writable(m.vframe), m.name + ": frame buffer");
    const uint8_t* src[1] = {img.rgb.data()};
    const int stride[1] = {img.width * 3};
    sws_scale(m.sws, src, stride, 0, m.height, m.vframe->data, m.vframe->linesize);
    m.vframe->pts = m.count++;
    check(avcodec_send_frame(m.venc, m.vframe), m.name + ": encoding a frame");
    m.drain(m.venc, m.vstream);
}

void VideoEncoder::finish() {
    Impl& m = *impl_;
    check(avcodec_send_frame(m.venc, nullptr), m.name + ": flushing video");
    m.drain(m.venc, m.vstream);
    if (m.audio) m.mux_audio();
    check(av_write_trailer(m.out), m.name + ": writing the MP4 trailer");
    check(avio_closep(&m.out->pb), m.name + ": closing");
    m.finished = true;
}

int VideoEncoder::frames() const { return impl_->count; }

}  // namespace oris::media
