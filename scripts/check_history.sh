#!/usr/bin/env bash
# Fails when the product narrates how it came about. README, docs, code, tests, examples,
# benches and scripts say what the crate is and does; its history lives in CHANGELOG.md and git.
#
#   bash scripts/check_history.sh            # the repository's product files
#   bash scripts/check_history.sh DIR...     # other files or folders (the self-test uses this)
#
# Caught (the patterns below): rounds of work named by ordinal or as this/last/previous,
# numbered issues, commit hashes and commits named as before or after, a "was ... before" pair, an
# earlier README, version or figure, "used to be", "no longer", first-person guesses. A line
# that must keep such a word for a domain reason goes into .ci/history-allow (one extended
# regex a line).
set -euo pipefail
cd "$(dirname "$0")/.."

ordinal='first|second|third|fourth|fifth|sixth|seventh|eighth|ninth|tenth|eleventh|twelfth|thirteenth|fourteenth|fifteenth|sixteenth|seventeenth|eighteenth|nineteenth|twentieth|[0-9]+(st|nd|rd|th)'
patterns=(
    "\\bsessions?\\b"
    "\\b(this|last|previous|next|earlier|${ordinal}) rounds?( of work)?\\b"
    "\\bissues? #?[0-9]+"
    "\\bthe issue'?s\\b"
    "\\bcommits? (before|after)\\b"
    "\\b(commit|hash) [0-9a-f]{7,40}\\b"
    "\\b[0-9a-f]{7,12}\\b[^|]*\\b(commit|landed)\\b"
    "\\bwas\\b[^.;:]{0,60}\\bbefore\\b"
    "\\b(previous|earlier|old) (README|readme|version|rendering|figures?|code|default|thumb)\\b"
    "\\bused to be\\b"
    "\\bno longer\\b"
    "\\b(my|our) guess\\b"
    "\\bI (think|guess|tried|measured|believe|suspect)\\b"
    "\\b(until|since) (this|the [a-z]+) (session|round|change)\\b"
)
regex=$(IFS='|'; echo "${patterns[*]}")

if [ $# -gt 0 ]; then
    targets=("$@")
    found=$(grep -rnIiE "$regex" -- "${targets[@]}" || true)
else
    targets=(README.md docs src tests examples benches scripts)
    found=$(git grep -nIiE "$regex" -- "${targets[@]}" ':!scripts/check_history.sh' || true)
fi
if [ -n "$found" ] && [ -f .ci/history-allow ]; then
    found=$(printf '%s\n' "$found" | grep -vE -f .ci/history-allow || true)
fi
if [ -n "$found" ]; then
    echo "These lines narrate development history; say what is true now (history goes to CHANGELOG.md):"
    printf '%s\n' "$found"
    exit 1
fi
echo "history check: clean (${targets[*]})"
