#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "pushlab/io/bag_reader.h"
#include "pushlab/io/bag_streams.h"

namespace pushlab {

// The frames of a sensor_msgs/Image or sensor_msgs/CompressedImage topic,
// decoded one at a time straight from the bag's bytes (nothing copied to
// disk). Raw encodings: mono8/16, rgb8/16, bgr8/16, rgba8, bgra8, bayer_*8/16,
// 8UC1/3, 16UC1, yuv422; compressed: whatever OpenCV's imdecode reads (JPEG,
// PNG). 16-bit images are scaled to 8 bits (value / 256).
class BagFrames {
 public:
  // Throws InputError when the topic is missing or of another type.
  BagFrames(const std::string& bag_path, const std::string& topic,
            const std::string& time, bool gray);
  ~BagFrames();

  // The next frame: its time in seconds on `time`'s clock, and the image
  // (grey CV_8UC1 or BGR) unless !decode. False at the end; InputError for
  // an encoding pushlab cannot read or an image that does not decode.
  bool next(cv::Mat* image, double* t, bool decode);

  // Steps over the next frame without reading it (the bag's index only).
  bool skip();

  long long count() const { return count_; }
  const std::string& where() const { return where_; }
  // What clock the times came from, and the receive-time lags so far.
  StreamClock clock() const;

 private:
  std::unique_ptr<BagReader> bag_;
  std::unique_ptr<BagCursor> cursor_;
  std::unique_ptr<BagDecoder> decoder_;
  std::string topic_;
  std::string time_;
  std::string where_;
  bool gray_ = true;
  bool compressed_ = false;
  long long count_ = 0;
  long long index_ = 0;
  LagStats lags_;
};

// Converts an Image message's pixels (encoding, step, is_bigendian) to
// 8-bit grey or BGR; throws InputError naming `where` for an unknown
// encoding or a data size that does not match.
cv::Mat ros_image_to_mat(const RosValue& image, bool gray,
                         const std::string& where);
// The pixels as they are, for storing them losslessly: mono and colour
// keep their depth (8 or 16 bits) with colour in OpenCV's BGR(A) order;
// Bayer and YUV images, which no image file stores as such, are converted
// to 8-bit BGR.
cv::Mat ros_image_native(const RosValue& image, const std::string& where);

}  // namespace pushlab
