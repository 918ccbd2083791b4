# Shared by bench/channel/run.sh and scene.sh (sourced): post-process one channel run folder
# again with the current tools/channel_post.py (TABLE_ONLY=1), at the slope the runs used
# (S, as cases/channel/run.sh: default 0.04) and the DEM step of the folder's materials.in.
repost() {
  local folder=$1 title=$2 dt
  dt=$(grep -m1 -oE "^variable +dt index [0-9.e+-]+" "$folder/materials.in" | awk '{print $4}')
  (cd "$folder" && /usr/bin/python3 "$root/tools/channel_post.py" . --slope "${S:-0.04}" \
    --dt "$dt" --title "$title" > post.log)
}
