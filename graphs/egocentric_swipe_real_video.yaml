graph: egocentric_swipe_real_video
description: >
  graphs/egocentric_swipe_real.yaml for video (EgoGestAR): the classical fingertip of the moving
  hand. Used by `handflow eval graphs/egocentric_swipe.yaml` for swipe_accuracy.egogestar and
  swipe_false_alarm_rate.egogestar (the TI1K still images keep running egocentric_swipe_real.yaml).
  On these clips the skin colour mask fails: curtains, corridor walls and bed sheets share the
  skin's chroma, and facing a window the hand is a dark silhouette (darker than the background,
  so the brighter Otsu class drops it, or with no skin chroma at all). What tells the hand here
  is that it moves: the mask is the frame difference after the camera's own motion is taken out
  (motion_mask), its largest blob the hand, the hull vertex farthest from where it enters the
  view the fingertip, as before; tip_tracker carries that fingertip (Lucas-Kanade) through the
  frames where it is missing or jumps to the wrist or a knuckle.
scheduler: { threads: 0, max_in_flight: 4 }
nodes:
  - id: camera
    type: video_source
    params: { uri: "${HANDFLOW_DATA:-../shared/data}/hands/egogestar/testvideo_left_1.mp4" }
  # |grey(t) - grey(t-3)| > 15 after warping grey(t-3) by the homography of tracked corners
  # (the head-worn camera turns; without it the textured curtains move everywhere) and scaling it
  # to the current mean (automatic exposure: the far window of the corridor clips flickers).
  # Dilated by 25 px so that the hand whose outline moved is one blob.
  # edge_tolerance_px 0.45: the threshold rises by 0.45 x the (smaller) grey gradient, so that a
  # still edge the warp left half a pixel off is not motion: left_4's window frame otherwise
  # merges with the hand and becomes its fingertip. It also removes the sideways jitter of the
  # finger's sides by which a vertical stroke is seen, and vertical swipes were lost (12 of 16
  # at 0.5 before tip_tracker); tip_tracker now carries the tip through those frames. With
  # tip_tracker and shape_hold_s 0.5, edge_tolerance_px 0 / 0.3 / 0.4 / 0.45 / 0.5 / 0.6 / 0.7:
  # 14 / 14 / 15 / 15 / 15 / 14 / 14 of 16 swipe videos (0.3: left_4 lost, 0.6 and 0.7: down_3),
  # 0 of 9 non-swipe videos firing; 0.5 with dilate_px 45: 10 of 16, 35 (and 1): 13 of 16.
  - id: motion
    type: motion_mask
    inputs: { image: camera.image }
    params: { frame_gap: 3, diff_thr: 15, dilate_px: 25, compensate: true, match_gain: true,
              edge_tolerance_px: 0.45 }
  # The largest moving blob (by area: the streaks of a background edge moving with the camera are
  # long and thin). A moving hand makes a blob of 20000-80000 px^2; once it stops only slivers
  # (the arm's edge, < 13000) are left, and min_area 15000 turns them into "no hand", which ends
  # the stroke for swipe_detector's settle_s (else the tip wanders over the slivers and the
  # stroke never comes to rest).
  - id: hand
    type: hand_contour
    inputs: { mask: motion.mask }
    params: { min_perimeter: 100, min_area: 15000, select: largest_area }
  - id: tip_raw
    type: pointing_fingertip
    inputs: { contour: hand.contour }
    params: { cap_arc_px: 22 }
  # The detected tip fails in bursts: the wrist corner or a knuckle is the farthest hull vertex
  # for a frame or two (down_3: frames 34, 44-45, 57), or the hand slows down and leaves no blob.
  # tip_tracker follows the last good tip by Lucas-Kanade and stands in for up to 20 frames; a
  # detection 40 px or more off the track has to come 3 times in a row to restart it. On
  # EgoGestAR: 13 -> 14 of 16 swipes (down_3), but square_1's sides become three swipes (its
  # track no longer breaks at the corners; swipe's shape_hold_s below drops them). Without
  # shape_hold_s, max_coast 5 / 10 / 20 / 30 / 45: 13 / 13 / 14 / 14 / 14 of 16 (1 of 9 non-swipe
  # videos with events each); confirm 2: 12 of 16 (2 of 9); gate_px 25 / 60: 13 / 12 of 16.
  - id: tracked
    type: tip_tracker
    inputs: { image: camera.image, tip: tip_raw.tip }
    params: { gate_px: 40, max_coast: 20, confirm: 3 }
  # max_jump_px: a tip 100 px away from the track is held for one frame: confirmed by the next
  # one it restarts the filter (a lost track), else it is dropped (a one-frame switch to another
  # blob, which the filter would smear over several frames).
  - id: tip
    type: one_euro_filter
    inputs: { tip: tracked.tip }
    params: { min_cutoff: 1.5, beta: 0.02, max_jump_px: 100 }
  # The swipe settings of graphs/egocentric_swipe.mediapipe_real_video.yaml (slow strokes judged
  # once over), with max_step 0.25 (0.15 cut a fast real swipe, left_2's 109 px step).
  # shape_hold_s 0.5: with tip_tracker, square_1's sides are clean strokes resting at the corners
  # (down, left, up); held, 'down' sees the tip turn left into the next side and is dropped, the
  # rest fall in the quiet 1.5 s after it. Without it square_1 is the one non-swipe video with
  # events; with edge_tolerance_px 0.5, 0.3 is too short for it (1 of 9 firing), 0.4 / 0.5 / 0.7
  # drop it (0 of 9, 15 of 16 swipes). It costs every event 0.5 s of delay.
  - id: swipe
    type: swipe_detector
    inputs: { tip: tip.tip }
    params: { window_s: 1.5, min_displacement: 0.25, dominance: 3.0, straightness: 0.8,
              refractory_s: 1.0, max_gap_s: 0.15, settle_s: 0.3, rest: 0.03, max_step: 0.25,
              shape_hold_s: 0.5, shape_turn: 0.1, shape_quiet_s: 1.5,
              ref_width: 640, ref_height: 480 }
  - id: events
    type: jsonl_writer
    inputs: { in: swipe.event }
    params: { path: swipes.jsonl, skip_empty: true }
