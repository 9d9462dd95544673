#include "frame_pipeline.h"

#include <chrono>

namespace lifeline::stereo_render {

FramePipeline::FramePipeline(const RenderSettings& settings, const std::string& output,
                             double frame_rate) {
  thread_ =
      std::thread([this, settings, output, frame_rate] { run(settings, output, frame_rate); });
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return ready_; });
  if (!error_.empty()) {
    const std::string e = error_;
    lock.unlock();
    thread_.join();
    throw RenderError(e);
  }
}

FramePipeline::~FramePipeline() {
  try {
    close();
  } catch (const std::exception&) {
    // close() reported it already, or nobody is left to tell.
  }
}

void FramePipeline::close() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  if (!error_.empty()) throw RenderError(error_);
}

void FramePipeline::run(RenderSettings settings, std::string output, double frame_rate) {
  std::unique_ptr<StereoRenderer> renderer;
  std::unique_ptr<FrameOutput> sink;
  try {
    renderer = std::make_unique<StereoRenderer>(settings);
    if (!output.empty())
      sink = std::make_unique<FrameOutput>(output, renderer->frame_width(),
                                           renderer->frame_height(), frame_rate);
  } catch (const std::exception& e) {
    std::lock_guard lock(mutex_);
    error_ = e.what();
    ready_ = true;
    changed_.notify_all();
    return;
  }
  std::unique_lock lock(mutex_);
  frame_width_ = renderer->frame_width();
  frame_height_ = renderer->frame_height();
  ready_ = true;
  changed_.notify_all();
  ViewState state;
  for (;;) {
    changed_.wait(lock, [&] { return has_pending_ || stop_; });
    if (!has_pending_) break;
    state = pending_;
    has_pending_ = false;
    busy_ = true;
    changed_.notify_all();  // the slot is free for the next submit
    lock.unlock();
    std::string failure;
    double seconds = 0.0;
    try {
      const auto start = std::chrono::steady_clock::now();
      const std::vector<std::uint8_t>& pixels = renderer->render(state);
      seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (sink) sink->push(pixels.data());
    } catch (const std::exception& e) {
      failure = e.what();
    }
    lock.lock();
    busy_ = false;
    last_frame_seconds_ = seconds;
    if (!failure.empty() && error_.empty()) error_ = failure;
    changed_.notify_all();
  }
  lock.unlock();
  try {
    if (sink) sink->flush();
  } catch (const std::exception& e) {
    lock.lock();
    if (error_.empty()) error_ = e.what();
    lock.unlock();
  }
  try {
    sink.reset();  // finishes the video
  } catch (const std::exception& e) {
    lock.lock();
    if (error_.empty()) error_ = e.what();
    lock.unlock();
  }
  renderer.reset();
}

void FramePipeline::submit(const ViewState& state) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return !has_pending_ || !error_.empty(); });
  if (!error_.empty()) throw RenderError(error_);
  pending_ = state;
  has_pending_ = true;
  changed_.notify_all();
}

void FramePipeline::finish() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return (!has_pending_ && !busy_) || !error_.empty(); });
  if (!error_.empty()) throw RenderError(error_);
}

double FramePipeline::last_frame_seconds() const {
  std::lock_guard lock(mutex_);
  return last_frame_seconds_;
}

}  // namespace lifeline::stereo_render
