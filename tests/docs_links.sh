#!/usr/bin/env bash
# Every relative markdown link in README.md, docs/**/*.md and examples/**/*.md reaches an existing file, and a
# link with an anchor into a markdown page (or into its own page) names one of that page's headings (GitHub's
# heading ids); every docs/….md path the tree names (code comments, help texts, scripts, tests) exists.
# Usage: tests/docs_links.sh SOURCE_DIR
set -euo pipefail
src=${1:?usage: docs_links.sh SOURCE_DIR}
cd "$src"
# GitHub's id of a heading: lower case, punctuation other than - and _ dropped, spaces as -. Bytes outside
# ASCII are dropped on both sides of the comparison (awk's tolower does not fold Δ to δ in every locale).
slugs() { sed -n 's/^#\{1,6\} \(.*\)$/\1/p' "$1" | LC_ALL=C awk '{ s = tolower($0); gsub(/[^a-z0-9 _-]/, "", s); gsub(/ /, "-", s); print s }'; }
ascii() { LC_ALL=C sed 's/[^a-z0-9_-]//g' <<<"$1"; }
problems=0 links=0
for page in README.md $(find docs examples -name '*.md' | sort); do
  dir=$(dirname "$page")
  # Links outside fenced code blocks: ](target), no scheme, no mail.
  while IFS= read -r target; do
    links=$((links + 1))
    path=${target%%#*} anchor=
    [[ $target == *#* ]] && anchor=${target#*#}
    if [ -z "$path" ]; then file=$page; else file=$dir/$path; fi
    if [ ! -e "$file" ]; then
      echo "$page: link ($target): $file does not exist"; problems=$((problems + 1)); continue
    fi
    if [ -n "$anchor" ] && [[ $file == *.md ]] && [ -f "$file" ]; then
      if ! slugs "$file" | grep -qxF -- "$(ascii "$anchor")"; then
        echo "$page: link ($target): $file has no heading with the id '$anchor'"; problems=$((problems + 1))
      fi
    fi
  done < <(awk '/^```/ { fence = !fence; next } !fence' "$page" | grep -o '\](\([^)[:space:]]*\))' | sed 's/^](//; s/)$//' |
           grep -v '^[a-z][a-z0-9+.-]*:' || true)
done
# Every docs/….md path named in the sources, scripts, tests and examples (comments, help texts) exists.
paths=0
while IFS=: read -r file path; do
  paths=$((paths + 1))
  [ -e "$path" ] || { echo "$file: names $path, which does not exist"; problems=$((problems + 1)); }
done < <(grep -rIo --exclude-dir=build --exclude-dir=node_modules --exclude-dir=.git --exclude-dir=out \
           'docs/[a-z0-9_/-]*\.md' . | sed 's|^\./||' | sort -u)
[ "$paths" -gt 0 ] || { echo "docs_links: no docs/ paths named in the sources under $src (wrong folder?)"; exit 1; }
[ "$links" -gt 0 ] || { echo "docs_links: no links found under $src (wrong folder?)"; exit 1; }
[ "$problems" -eq 0 ] || { echo "docs_links: $problems problems in $links links and $paths named docs/ paths"; exit 1; }
echo "docs_links: all $links relative links resolve, all $paths docs/ paths named in the tree exist"
