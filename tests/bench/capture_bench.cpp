// Capture speed on the bundled GRID clips (360x288, 25 fps, 75 frames), next to the rate at
// which the same clips merely decode. Reported as items (frames) per second. Two more measure
// what decoding straight to luma could save (README, "batch / decode rate"): the same clips
// decoded by libavcodec and left in its YUV 4:2:0 planes (no conversion to BGR, no copy), and
// OpenCV's BGR-to-grey conversion of their decoded frames alone.

#include <filesystem>
#include <memory>
#include <string>

#include <stdexcept>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include "capture/capture.h"

namespace {

const std::string kClips[] = {"swwp2s", "pwij3p", "lbax4n", "bbaf2n"};

std::string clip_path(int i) {
    return (std::filesystem::path(ORIS_TEST_DATA_DIR) / "capture" / (kClips[i] + ".mpg")).string();
}

void BM_DecodeOnly(benchmark::State& state) {
    const auto path = clip_path(static_cast<int>(state.range(0)));
    std::int64_t frames = 0;
    for (auto _ : state) {
        cv::VideoCapture cap(path, cv::CAP_FFMPEG);
        cv::Mat img;
        while (cap.read(img)) {
            benchmark::DoNotOptimize(img.data);
            ++frames;
        }
    }
    state.SetItemsProcessed(frames);
    state.counters["frames"] = static_cast<double>(frames) / static_cast<double>(state.iterations());
    state.SetLabel(kClips[state.range(0)]);
}

// Every frame of the clip decoded by libavcodec (one thread) and left in the decoder's planes:
// what a luma-only capture would start from.
std::int64_t decode_to_yuv(const std::string& path) {
    AVFormatContext* in = nullptr;
    if (avformat_open_input(&in, path.c_str(), nullptr, nullptr) < 0) throw std::runtime_error(path + ": cannot open");
    std::unique_ptr<AVFormatContext, void (*)(AVFormatContext*)> in_guard(in, [](AVFormatContext* c) { avformat_close_input(&c); });
    if (avformat_find_stream_info(in, nullptr) < 0) throw std::runtime_error(path + ": no stream info");
    const int stream = av_find_best_stream(in, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
    if (stream < 0) throw std::runtime_error(path + ": no video stream");
    const AVCodec* codec = avcodec_find_decoder(in->streams[stream]->codecpar->codec_id);
    AVCodecContext* ctx = avcodec_alloc_context3(codec);
    std::unique_ptr<AVCodecContext, void (*)(AVCodecContext*)> ctx_guard(ctx, [](AVCodecContext* c) { avcodec_free_context(&c); });
    avcodec_parameters_to_context(ctx, in->streams[stream]->codecpar);
    ctx->thread_count = 1;
    if (avcodec_open2(ctx, codec, nullptr) < 0) throw std::runtime_error(path + ": cannot open the decoder");
    AVPacket* pkt = av_packet_alloc();
    AVFrame* frame = av_frame_alloc();
    std::int64_t n = 0;
    auto drain = [&] {
        while (avcodec_receive_frame(ctx, frame) == 0) {
            benchmark::DoNotOptimize(frame->data[0]);
            ++n;
        }
    };
    while (av_read_frame(in, pkt) >= 0) {
        if (pkt->stream_index == stream && avcodec_send_packet(ctx, pkt) == 0) drain();
        av_packet_unref(pkt);
    }
    avcodec_send_packet(ctx, nullptr);
    drain();
    av_frame_free(&frame);
    av_packet_free(&pkt);
    return n;
}

void BM_DecodeToYuv(benchmark::State& state) {
    const auto path = clip_path(static_cast<int>(state.range(0)));
    std::int64_t frames = 0;
    for (auto _ : state) frames += decode_to_yuv(path);
    state.SetItemsProcessed(frames);
    state.counters["frames"] = static_cast<double>(frames) / static_cast<double>(state.iterations());
    state.SetLabel(kClips[state.range(0)]);
}

// cv::cvtColor BGR to grey of the clip's frames (decoded once, before the timing).
void BM_BgrToGrey(benchmark::State& state) {
    const auto path = clip_path(static_cast<int>(state.range(0)));
    std::vector<cv::Mat> bgr;
    cv::VideoCapture cap(path, cv::CAP_FFMPEG);
    for (cv::Mat img; cap.read(img);) bgr.push_back(img.clone());
    std::int64_t frames = 0;
    cv::Mat grey;
    for (auto _ : state)
        for (const auto& img : bgr) {
            cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
            benchmark::DoNotOptimize(grey.data);
            ++frames;
        }
    state.SetItemsProcessed(frames);
    state.SetLabel(kClips[state.range(0)]);
}

void BM_Capture(benchmark::State& state) {
    static std::unique_ptr<oris::capture::Capturer> capturer;  // the model loads once
    if (!capturer) capturer = std::make_unique<oris::capture::Capturer>(oris::capture::CaptureOptions{});
    const auto path = clip_path(static_cast<int>(state.range(0)));
    std::int64_t frames = 0;
    int valid = 0, detections = 0;
    for (auto _ : state) {
        oris::capture::CaptureStats stats;
        const auto track = capturer->capture(path, &stats);
        benchmark::DoNotOptimize(track.frames.data());
        frames += stats.frames;
        valid = stats.valid;
        detections = stats.detector_runs;
    }
    state.SetItemsProcessed(frames);
    state.counters["valid"] = valid;
    state.counters["detector_runs"] = detections;
    state.SetLabel(kClips[state.range(0)]);
}

}  // namespace

BENCHMARK(BM_DecodeOnly)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DecodeToYuv)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BgrToGrey)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Capture)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
    cv::setNumThreads(1);  // one core: no OpenCV worker threads (pin the process with taskset)
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
