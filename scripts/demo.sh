#!/usr/bin/env bash
# README command 1: install dependencies, build, and run the main job on the
# bundled demo, end to end. Outputs go to ./demo-output:
#   1. the engine and the face: visemes, trajectories and a rendered clip of
#      "Eu falo papa" (fala demo);
#   2. the stimuli: protocols/demo.toml's 405 files (27 logatomes x 5 SNRs x
#      audio-only / talking head cdv / talking head civ), TTS speech;
#   3. a simulated panel through the session store (fala session simulate);
#   4. the analysis report of that panel (fala analyze).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
export ALSOFT_DRIVERS=${ALSOFT_DRIVERS:-null}
fala=./build/app/fala
out=demo-output
subjects=${FALA_DEMO_SUBJECTS:-12}

echo "== 1/4 the talking head on the bundled utterance"
$fala demo -o "$out"

echo "== 2/4 the stimulus set of protocols/demo.toml"
$fala stimuli build protocols/demo.toml -o "$out/stimuli" --jobs "$(nproc)"

echo "== 3/4 a simulated panel of $subjects subjects"
# simulate's default database, beside the set and its protocol.toml; real subjects' answers go to
# study.db, and the two never share a database.
db="$out/stimuli/simulated.db"
rm -f "$db" "$db-wal" "$db-shm"
$fala session simulate "$out/stimuli" --subjects "$subjects" --seed 1
$fala session export "$db" -o "$out/simulated-trials.csv"

echo "== 4/4 the analysis report (simulated subjects, so --include-simulated; the report says SIMULATED)"
$fala analyze "$db" --include-simulated -o "$out/report"

cat <<MSG

Done. What is where:
  $out/eu-falo-papa.mkv          the talking head speaking "Eu falo papa"
  $out/trajectory-cdv.png        its fiducial trajectories (context-dependent visemes)
  $out/stimuli/                  405 stimulus clips, manifest.csv / manifest.json
  $db, $out/simulated-trials.csv
                                 the simulated panel's answers (SQLite; tidy CSV)
  $out/report/index.html         the results of the SIMULATED panel: % correct against SNR (Fig. 14),
                                 gains, tests, GLMM, SRTs and the visual benefit in dB

To run a real session with a subject (a window; headphones on):
  $fala session run $out/stimuli --subject S01
(the answers go to $out/stimuli/study.db, never to the simulated panel's database;
the window plays each clip once and takes one answer; the operator can pause
or abort at any time, and the same command resumes after a crash). Then:
  $fala analyze $out/stimuli/study.db -o $out/my-report
MSG
