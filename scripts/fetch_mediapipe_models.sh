#!/usr/bin/env bash
# Fetches MediaPipe's hand models (landmark lite/full, palm detection lite/full) from the npm
# registry into a local cache and verifies them against plugins/mediapipe_hands/models.sha256.
#
# The models are never committed: the npm package @mediapipe/hands is the pinned source.
# Landmark models ship as plain files; the palm detectors sit inside
# hands_solution_packed_assets.data at the byte ranges listed by
# hands_solution_packed_assets_loader.js (checked against that file at fetch time).
#
# Usage: scripts/fetch_mediapipe_models.sh [--update-checksums]
#   HANDFLOW_MODEL_DIR  target folder (default: $HOME/.cache/handflow/mediapipe)
#   --update-checksums  (maintainers, when bumping the package version) rewrite models.sha256
#                       from freshly fetched files after the structural checks pass.
set -euo pipefail

readonly kPackage="@mediapipe/hands"
readonly kVersion="0.4.1675469240"
readonly kTarball="mediapipe-hands-${kVersion}.tgz"
readonly kPackedData="hands_solution_packed_assets.data"
readonly kPackedSize=4326731
# name start end (end exclusive), from hands_solution_packed_assets_loader.js.
readonly kPackedRanges=(
  "palm_detection_full.tflite 11 2341291"
  "palm_detection_lite.tflite 2341291 4326731"
)
readonly kPlainFiles=(hand_landmark_lite.tflite hand_landmark_full.tflite)
readonly kAllFiles=(hand_landmark_lite.tflite hand_landmark_full.tflite
                    palm_detection_lite.tflite palm_detection_full.tflite)

script_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
sha_file="$(dirname "${script_dir}")/plugins/mediapipe_hands/models.sha256"
model_dir="${HANDFLOW_MODEL_DIR:-${HOME}/.cache/handflow/mediapipe}"
update_checksums=0

die() { echo "fetch_mediapipe_models: error: $*" >&2; exit 1; }
info() { echo "fetch_mediapipe_models: $*"; }

for arg in "$@"; do
  case "${arg}" in
    --update-checksums) update_checksums=1 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) die "unknown argument '${arg}' (see --help)" ;;
  esac
done

command -v sha256sum >/dev/null || die "sha256sum not found (coreutils)"

# True when every model exists in model_dir and matches models.sha256.
all_verified() {
  [[ -f "${sha_file}" ]] || return 1
  local f
  for f in "${kAllFiles[@]}"; do [[ -f "${model_dir}/${f}" ]] || return 1; done
  (cd "${model_dir}" && sha256sum --check --quiet --strict "${sha_file}") >/dev/null 2>&1
}

# A TFLite model is a FlatBuffer: 4-byte root offset, then the file identifier "TFL3".
check_tflite() {
  local path="$1" min_size="$2" size ident
  size=$(stat -c %s "${path}")
  (( size >= min_size )) || die "$(basename "${path}"): ${size} bytes, expected >= ${min_size}"
  ident=$(dd if="${path}" bs=1 skip=4 count=4 status=none)
  [[ "${ident}" == "TFL3" ]] || die "$(basename "${path}"): no TFLite identifier 'TFL3' at offset 4"
}

if (( ! update_checksums )) && all_verified; then
  info "models in ${model_dir} already verified"
  exit 0
fi

[[ -f "${sha_file}" || ${update_checksums} -eq 1 ]] ||
  die "${sha_file} is missing (it is part of the source tree; restore it from git)"
command -v npm >/dev/null || die "npm not found: install Node.js/npm (Debian: apt-get install npm)"
command -v tar >/dev/null || die "tar not found"
mkdir -p "$(dirname "${sha_file}")"

mkdir -p "${model_dir}" || die "cannot create ${model_dir}"
work="$(mktemp -d "${model_dir}/.fetch.XXXXXX")"
trap 'rm -rf "${work}"' EXIT

info "downloading ${kPackage}@${kVersion} from the npm registry"
(cd "${work}" && npm pack --silent "${kPackage}@${kVersion}" >/dev/null) ||
  die "npm pack ${kPackage}@${kVersion} failed (network or registry problem?)"
[[ -f "${work}/${kTarball}" ]] || die "npm pack did not produce ${kTarball}"

members=()
for f in "${kPlainFiles[@]}" "${kPackedData}" hands_solution_packed_assets_loader.js; do
  members+=("package/${f}")
done
tar -xzf "${work}/${kTarball}" -C "${work}" "${members[@]}" ||
  die "${kTarball} lacks one of: ${members[*]}"

data="${work}/package/${kPackedData}"
data_size=$(stat -c %s "${data}")
(( data_size == kPackedSize )) ||
  die "${kPackedData} is ${data_size} bytes, expected ${kPackedSize} (package changed?)"

for entry in "${kPackedRanges[@]}"; do
  read -r name start end <<<"${entry}"
  # The loader script is the authority on where each file lives in the .data blob.
  grep -qF "${name}\", \"start\": ${start}, \"end\": ${end}}" \
    "${work}/package/hands_solution_packed_assets_loader.js" ||
    die "loader script does not list ${name} at bytes ${start}-${end} (package changed?)"
  dd if="${data}" of="${work}/${name}" iflag=skip_bytes,count_bytes bs=65536 \
    skip="${start}" count="$((end - start))" status=none || die "cutting ${name} failed"
  got=$(stat -c %s "${work}/${name}")
  (( got == end - start )) || die "${name}: cut ${got} bytes, expected $((end - start))"
done
for f in "${kPlainFiles[@]}"; do mv "${work}/package/${f}" "${work}/${f}"; done

# Sizes are loose lower bounds: each model is > 1 MB of float16 weights.
for f in "${kAllFiles[@]}"; do check_tflite "${work}/${f}" 1000000; done

if (( update_checksums )); then
  (cd "${work}" && sha256sum "${kAllFiles[@]}") >"${sha_file}"
  info "wrote ${sha_file}"
else
  (cd "${work}" && sha256sum --check --quiet --strict "${sha_file}") >&2 ||
    die "downloaded models do not match ${sha_file} (tampered download or changed package)"
fi

chmod 0644 "${work}"/*.tflite
for f in "${kAllFiles[@]}"; do mv -f "${work}/${f}" "${model_dir}/${f}"; done
all_verified || die "models in ${model_dir} failed verification after install"
info "models verified and installed in ${model_dir}"
