// The MediaPipe hands plugin: mp_palm_detector, mp_hand_landmarks, mp_index_fingertip.
// Load it with `plugins: [../build/plugins/mediapipe_hands.so]` in a graph, `--plugin PATH`, or
// HANDFLOW_PLUGIN_PATH. Models: scripts/fetch_mediapipe_models.sh.
#include "core/plugin.hpp"
#include "plugins/mediapipe_hands/hand_landmarks.hpp"
#include "plugins/mediapipe_hands/index_fingertip.hpp"
#include "plugins/mediapipe_hands/palm_detector.hpp"

HF_PLUGIN_ENTRY(host) {
  host.add(handflow::mp::PalmDetectorNode::spec());
  host.add(handflow::mp::HandLandmarksNode::spec());
  host.add(handflow::mp::IndexFingertipNode::spec());
}
