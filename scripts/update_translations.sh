#!/usr/bin/env bash
# Re-extracts the tr() strings into translations/rovis_de.ts (lupdate) and fills in the German
# text (translations/german.py: add new strings there). The build compiles the .ts with lrelease.
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$top"
/usr/lib/qt6/bin/lupdate -no-obsolete -locations none ui app/gui -ts translations/rovis_de.ts
python3 translations/german.py translations/rovis_de.ts
