// The freenect plugin: kinect_source (plugins/freenect/README.md).
#include "core/plugin.hpp"
#include "plugins/freenect/kinect_source.hpp"

HF_PLUGIN_ENTRY(host) {
  host.add(hf::kinect::KinectSource::spec());
}
