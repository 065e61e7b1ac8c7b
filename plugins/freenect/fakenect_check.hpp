// Checks a fakenect recording folder before libfreenect's fakenect replay library sees it: that
// library exit()s the whole process, printing to stdout, on a missing INDEX.txt or a missing
// file mid-run, and plays a short file as garbage. Throws hf::RuntimeError naming the folder and
// the first bad entry.
#pragma once

#include <string>

namespace hf::kinect {

// Whether the libfreenect loaded into this process is the fakenect replay library (it lacks
// freenect_list_device_attributes, which every real libfreenect 0.5 has).
bool fakenect_loaded();

// Throws unless DIR holds an INDEX.txt whose every line names an r-/d-/a- file of the right size.
void check_fakenect_dir(const std::string& dir);

}  // namespace hf::kinect
