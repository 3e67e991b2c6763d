// The dashboard's static files (page, script, style, Chart.js), compiled into the
// program: no request path ever reaches the file system.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace dpw::dashboard {

// One embedded file. Value type; the bytes are static.
struct Asset {
  const char* path;  // URL path, e.g. "/static/dashboard.js"
  const char* mime;  // Content-Type
  const unsigned char* data;
  size_t size;
};

// Returns every embedded file.
const std::vector<Asset>& Assets();

// Returns the embedded file served at `path`, or nullptr.
const Asset* FindAsset(const std::string& path);

}  // namespace dpw::dashboard
