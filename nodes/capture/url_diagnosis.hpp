// Why a stream URL did not open, found by asking the network ourselves: FFmpeg's reason ("failed
// to resolve hostname", "connection refused") only reaches its own log, and cv::VideoCapture
// answers just "false".
#pragma once

#include <string>

namespace hf::nodes {

// For a URL (scheme://[user@]host[:port]/...) that cv::VideoCapture could not open: "cannot
// resolve host 'h' (...)", "h:p refused the connection", "h:p did not answer within N ms", or,
// when the host accepts a connection, that the stream at that path is not one FFmpeg can read.
// Schemes without a known TCP port (udp, srt, ...) are only resolved.
std::string diagnose_url(const std::string& url, int timeout_ms = 2000);

}  // namespace hf::nodes
