#include "media/video_encoder.h"

#include <string>
#include <vector>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/audio_fifo.h>
#include <libavutil/channel_layout.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswresample/swresample.h>
#include <libswscale/swscale.h>
}

#include "rig/vocab/errors.h"

namespace oris::media {
namespace {

std::string av_error(int code) {
    char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
    av_strerror(code, buf, sizeof buf);
    return buf;
}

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
    std::optional<std::filesystem::path> audio;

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

    void open_audio_encoder(AVCodecContext* dec) {
        const AVCodec* codec = avcodec_find_encoder(AV_CODEC_ID_AAC);
        if (!codec) throw IoError(name + ": FFmpeg has no AAC encoder");
        aenc = avcodec_alloc_context3(codec);
        aenc->sample_fmt = AV_SAMPLE_FMT_FLTP;
        aenc->bit_rate = 128000;
        aenc->sample_rate = dec->sample_rate > 0 ? dec->sample_rate : 48000;
        av_channel_layout_default(&aenc->ch_layout,
                                  std::min(2, std::max(1, dec->ch_layout.nb_channels)));
        aenc->time_base = AVRational{1, aenc->sample_rate};
        if (out->oformat->flags & AVFMT_GLOBALHEADER) aenc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
        check(avcodec_open2(aenc, codec, nullptr), name + ": opening the AAC encoder");
        astream = avformat_new_stream(out, nullptr);
        check(avcodec_parameters_from_context(astream->codecpar, aenc), name + ": audio stream");
        astream->time_base = aenc->time_base;
    }

    // Decodes the whole audio file, resamples it to the encoder's format and encodes it.
    void mux_audio() {
        AVFormatContext* in = nullptr;
        const std::string an = audio->string();
        check(avformat_open_input(&in, an.c_str(), nullptr, nullptr), an + ": cannot open audio");
        struct InGuard {
            AVFormatContext** p;
            ~InGuard() { avformat_close_input(p); }
        } in_guard{&in};
        check(avformat_find_stream_info(in, nullptr), an + ": reading stream info");
        const AVCodec* dcodec = nullptr;
        const int si = av_find_best_stream(in, AVMEDIA_TYPE_AUDIO, -1, -1, &dcodec, 0);
        check(si, an + ": no audio stream");
        AVCodecContext* dec = avcodec_alloc_context3(dcodec);
        struct DecGuard {
            AVCodecContext** p;
            ~DecGuard() { avcodec_free_context(p); }
        } dec_guard{&dec};
        check(avcodec_parameters_to_context(dec, in->streams[si]->codecpar),
              an + ": decoder parameters");
        check(avcodec_open2(dec, dcodec, nullptr), an + ": opening the audio decoder");

        SwrContext* swr = nullptr;
        check(swr_alloc_set_opts2(&swr,
                                  &aenc->ch_layout,
                                  aenc->sample_fmt,
                                  aenc->sample_rate,
                                  &dec->ch_layout,
                                  dec->sample_fmt,
                                  dec->sample_rate,
                                  0,
                                  nullptr),
              an + ": resampler");
        struct SwrGuard {
            SwrContext** p;
            ~SwrGuard() { swr_free(p); }
        } swr_guard{&swr};
        check(swr_init(swr), an + ": resampler");
        AVAudioFifo* fifo =
            av_audio_fifo_alloc(aenc->sample_fmt, aenc->ch_layout.nb_channels, 4096);
        struct FifoGuard {
            AVAudioFifo* p;
            ~FifoGuard() { av_audio_fifo_free(p); }
        } fifo_guard{fifo};
        AVFrame* in_frame = av_frame_alloc();
        AVFrame* out_frame = av_frame_alloc();
        struct FrameGuard {
            AVFrame** a;
            AVFrame** b;
            ~FrameGuard() {
                av_frame_free(a);
                av_frame_free(b);
            }
        } frame_guard{&in_frame, &out_frame};
        const int frame_size = aenc->frame_size > 0 ? aenc->frame_size : 1024;
        int64_t next_pts = 0;

        auto encode_from_fifo = [&](bool flush) {
            while (av_audio_fifo_size(fifo) >= frame_size ||
                   (flush && av_audio_fifo_size(fifo) > 0)) {
                const int n = std::min(frame_size, av_audio_fifo_size(fifo));
                av_frame_unref(out_frame);
                out_frame->nb_samples = n;
                out_frame->format = aenc->sample_fmt;
                out_frame->sample_rate = aenc->sample_rate;
                check(av_channel_layout_copy(&out_frame->ch_layout, &aenc->ch_layout),
                      an + ": layout");
                check(av_frame_get_buffer(out_frame, 0), an + ": audio buffer");
                if (av_audio_fifo_read(fifo, reinterpret_cast<void**>(out_frame->data), n) < n)
                    throw IoError(an + ": audio fifo read");
                out_frame->pts = next_pts;
                next_pts += n;
                check(avcodec_send_frame(aenc, out_frame), name + ": encoding audio");
                drain(aenc, astream);
            }
        };
        auto convert = [&](const AVFrame* f) {
            const int max_out = swr_get_out_samples(swr, f ? f->nb_samples : 0);
            if (max_out <= 0) return;
            uint8_t** buf = nullptr;
            check(av_samples_alloc_array_and_samples(
                      &buf, nullptr, aenc->ch_layout.nb_channels, max_out, aenc->sample_fmt, 0),
                  an + ": audio buffer");
            const int got = swr_convert(swr,
                                        buf,
                                        max_out,
                                        f ? const_cast<const uint8_t**>(f->extended_data) : nullptr,
                                        f ? f->nb_samples : 0);
            if (got > 0) av_audio_fifo_write(fifo, reinterpret_cast<void**>(buf), got);
            av_freep(&buf[0]);
            av_freep(&buf);
            check(got, an + ": resampling");
        };
        AVPacket* ipkt = av_packet_alloc();
        struct PktGuard {
            AVPacket** p;
            ~PktGuard() { av_packet_free(p); }
        } pkt_guard{&ipkt};
        auto receive_all = [&] {
            while (true) {
                const int r = avcodec_receive_frame(dec, in_frame);
                if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
                check(r, an + ": decoding audio");
                convert(in_frame);
                encode_from_fifo(false);
            }
        };
        while (av_read_frame(in, ipkt) >= 0) {
            if (ipkt->stream_index == si) {
                check(avcodec_send_packet(dec, ipkt), an + ": decoding audio");
                receive_all();
            }
            av_packet_unref(ipkt);
        }
        avcodec_send_packet(dec, nullptr);
        receive_all();
        convert(nullptr);
        encode_from_fifo(true);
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
    m.audio = audio;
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
        // the audio encoder's parameters come from the input file, opened once here for them
        AVFormatContext* in = nullptr;
        const std::string an = audio->string();
        check(avformat_open_input(&in, an.c_str(), nullptr, nullptr), an + ": cannot open audio");
        const int fi = avformat_find_stream_info(in, nullptr);
        const AVCodec* dcodec = nullptr;
        const int si =
            fi < 0 ? fi : av_find_best_stream(in, AVMEDIA_TYPE_AUDIO, -1, -1, &dcodec, 0);
        if (si < 0) {
            avformat_close_input(&in);
            check(si, an + ": no audio stream");
        }
        AVCodecContext* dec = avcodec_alloc_context3(dcodec);
        avcodec_parameters_to_context(dec, in->streams[si]->codecpar);
        try {
            m.open_audio_encoder(dec);
        } catch (...) {
            avcodec_free_context(&dec);
            avformat_close_input(&in);
            throw;
        }
        avcodec_free_context(&dec);
        avformat_close_input(&in);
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
