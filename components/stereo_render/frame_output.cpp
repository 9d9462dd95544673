#include "frame_output.h"

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <pthread.h>
#include <unistd.h>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

namespace lifeline::stereo_render {
namespace {

constexpr std::size_t kRing = 3;

bool is_video(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".mp4" || ext == ".mkv" || ext == ".mov";
}

// Quotes a path for the shell that popen runs.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The program's full path on PATH, or empty.
std::string on_path(const char* program) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (std::size_t start = 0; start <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::filesystem::path candidate =
        std::filesystem::path(dirs.substr(start, end - start)) / program;
    if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
    start = end + 1;
  }
  return {};
}

}  // namespace

FrameOutput::FrameOutput(const std::string& output, int width, int height, double frame_rate)
    : path_(output), width_(width), height_(height), video_(is_video(output)) {
  namespace fs = std::filesystem;
  const std::size_t bytes = static_cast<std::size_t>(width) * height * 4;
  if (video_) {
    const std::string ffmpeg = on_path("ffmpeg");
    if (ffmpeg.empty())
      throw std::runtime_error("writing " + output + " needs ffmpeg, which is not on PATH");
    const fs::path parent = fs::path(output).parent_path();
    std::error_code ec;
    if (!parent.empty()) fs::create_directories(parent, ec);
    if (ec) throw std::runtime_error("cannot create " + parent.string() + ": " + ec.message());
    char rate[32];
    std::snprintf(rate, sizeof rate, "%.6g", frame_rate);
    // Frames arrive bottom row first; ffmpeg flips them. yuv420p wants even sizes.
    const std::string command =
        quoted(ffmpeg) + " -hide_banner -loglevel error -y -f rawvideo -pix_fmt rgba -s " +
        std::to_string(width) + "x" + std::to_string(height) + " -r " + rate +
        " -i - -vf 'vflip,pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -preset veryfast "
        "-pix_fmt yuv420p " +
        quoted(output);
    pipe_ = popen(command.c_str(), "w");
    if (!pipe_) throw std::runtime_error("cannot start ffmpeg for " + output);
  } else {
    std::error_code ec;
    fs::create_directories(output, ec);
    if (ec || !fs::is_directory(output))
      throw std::runtime_error("cannot create the frame directory " + output +
                               (ec ? ": " + ec.message() : std::string()));
    flipped_.resize(bytes);
  }
  ring_.assign(kRing, std::vector<std::uint8_t>(bytes));
  writer_ = std::thread([this] { write_loop(); });
}

FrameOutput::~FrameOutput() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  writer_.join();
  if (pipe_) pclose(pipe_);
}

void FrameOutput::push(const std::uint8_t* rgba) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return queued_ < kRing || !error_.empty(); });
  if (!error_.empty()) throw std::runtime_error(error_);
  std::vector<std::uint8_t>& slot = ring_[(head_ + queued_) % kRing];
  std::memcpy(slot.data(), rgba, slot.size());
  ++queued_;
  ++pushed_;
  lock.unlock();
  changed_.notify_all();
}

void FrameOutput::flush() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return queued_ == 0 || !error_.empty(); });
  if (!error_.empty()) throw std::runtime_error(error_);
  if (pipe_) std::fflush(pipe_);
}

void FrameOutput::write_loop() {
  // A dead ffmpeg must fail a write with EPIPE, not kill the simulation with SIGPIPE: the
  // signal goes to the writing thread, which blocks it.
  sigset_t pipe_signal;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, nullptr);
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return queued_ > 0 || stop_; });
    if (queued_ == 0) return;  // stopping, nothing left
    const std::vector<std::uint8_t>& frame = ring_[head_];
    const long index = written_;
    lock.unlock();
    std::string failure;
    try {
      write(frame, index);
    } catch (const std::exception& e) {
      failure = e.what();
    }
    lock.lock();
    if (!failure.empty() && error_.empty()) error_ = failure;
    head_ = (head_ + 1) % kRing;
    --queued_;
    ++written_;
    changed_.notify_all();
  }
}

void FrameOutput::write(const std::vector<std::uint8_t>& frame, long index) {
  if (video_) {
    if (std::fwrite(frame.data(), 1, frame.size(), pipe_) != frame.size())
      throw std::runtime_error("ffmpeg stopped taking frames for " + path_);
    return;
  }
  const std::size_t row = static_cast<std::size_t>(width_) * 4;
  for (int y = 0; y < height_; ++y)
    std::memcpy(flipped_.data() + row * y, frame.data() + row * (height_ - 1 - y), row);
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06ld.png", index);
  const std::string file = (std::filesystem::path(path_) / name).string();
  // Fast compression: a full-size stereo PNG at the default level takes about 200 ms.
  stbi_write_png_compression_level = 2;
  if (!stbi_write_png(file.c_str(), width_, height_, 4, flipped_.data(), static_cast<int>(row)))
    throw std::runtime_error("cannot write " + file);
}

}  // namespace lifeline::stereo_render
