// The dds plugin: dds_publish and dds_subscribe over Cyclone DDS (plugins/dds/README.md).
#include "core/plugin.hpp"
#include "plugins/dds/dds_publish.hpp"
#include "plugins/dds/dds_subscribe.hpp"

HF_PLUGIN_ENTRY(host) {
  host.add(hf::dds::DdsPublish::spec());
  host.add(hf::dds::DdsSubscribe::spec());
}
