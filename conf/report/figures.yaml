# Every figure of the paper that the pipeline reproduces (S*: our additions), as the report shows
# them. Data, not parameters: not in the Hydra defaults list nor in params.yaml; stage `report`
# lists it as a dep (paths.report_figures) and resolves its ${...} against the composed
# configuration (rsn.report.tables).
figures:
  - number: "4"
    title: Mayo segmentation
    caption: "Raw depth image I_D, the Otsu foreground mask M_fg and the mayo mask M_mayo chosen by rectangularity."
    config: segmentation.mayo
    path: ${paths.segmentation_reports}/figures/figure4_mayo.png
  - number: "5"
    title: Codebook clusters
    caption: "GMM codebook entries of the foreground and background classes: weight w_k and hue-saturation histogram hist_k of each, with the cluster's average patch."
    config: segmentation.codebook
    path: ${paths.segmentation_reports}/figures/figure5_codebooks.png
  - number: "6"
    title: Pose estimation
    caption: "A pile's mask, colour and depth; Hough lines, the perpendicular scanning line through the centroid and the initial grasp point; the depth profile along that line and sigma_h against sigma_ref."
    config: grasp
    path: ${paths.grasp_figures}/fig6_pose.png
  - number: "8"
    title: Force readings of one reactive pick
    caption: "The four normalised sensor forces (eq. 6) of one reactive grasp in the rig, with its contact peaks."
    config: grasp
    path: ${paths.grasp_figures}/fig8_trace.png
  - number: "10"
    title: Instrument recognition framework
    caption: "Foreground from the background model, contour, major axis, upright rotation, handle-down flip and the ROI image R, for one example of each class."
    config: recognition
    path: ${paths.recognition_reports}/figures/figure10.png
  - number: "11"
    title: Precision-recall curves
    caption: "The proposed weighted-backprojection segmentation, its smoothed variant (grouped split), grabCut and the snake on the same frames (one rotation per original); AUC and max F1 with their 95% bootstrap intervals over originals in the legend, stars at max F1."
    config: segmentation
    path: ${paths.segmentation_reports}/figures/figure11_pr.png
  - number: "13"
    title: Picking success rate
    caption: "Per-instrument pick success with Wilson 95% intervals and false alarms per success, reactive grasping (RG) against open-loop grasping (OLG), in the pybullet rig: the paper's protocol (10 picks per type) and the powered paired study."
    config: grasp
    path: ${paths.grasp_figures}/fig13_success.png
  - number: "G1"
    title: Sensing bench
    caption: "The tilt the reactive loop reads from the four forces against the true face-to-surface tilt, on a steel plate at known tilts and azimuths and on the instruments; the shaded range lies beyond the headline (tilts up to 20 deg)."
    config: grasp.analysis
    path: ${paths.grasp_figures}/sensing_bench.png
  - number: "G2"
    title: Dose-response to orientation error
    caption: "Pick success of RG and OLG against the orientation error added to the pose estimate, with Wilson 95% intervals (paired scenes per level), the fitted logistic curves, the paper's two rates (dotted) and the added error at which OLG's curve falls to the paper's 0.64 (dashed)."
    config: grasp.analysis
    path: ${paths.grasp_figures}/sensitivity.png
  - number: "G3"
    title: The depth camera
    caption: "Two of the dataset's originals (colour and Kinect depth) beside a rig scene under the fitted kinect camera and the ideal one; depth contrast-stretched (2nd-98th percentile), nearer is brighter."
    config: grasp.depth_model
    path: ${paths.grasp_figures}/depth_model.png
  - number: "14"
    title: Recognition accuracy
    caption: "Accuracy of HOG, EFD and ROI-HOG features with five classifiers (grouped 5-fold CV, mean and standard deviation), with the average and maximum over classifiers."
    config: recognition
    path: ${paths.recognition_reports}/figures/figure14.png
  - number: "S1"
    title: Example segmentations
    caption: "Test-fold images segmented by the four methods at their pooled max-F1 operating points (each baseline with its fold's chosen candidate), next to the ground truth."
    config: segmentation
    path: ${paths.segmentation_reports}/figures/examples.png
  - number: "S2"
    title: Confusion matrix of the best recognition model
    caption: "Out-of-fold predictions of the best (feature, classifier) pair."
    config: recognition
    path: ${paths.recognition_reports}/figures/confusion.png
  - number: "T1"
    title: Clearing a tray
    caption: "One tray as the rig camera sees it (height above the tray) before the first attempt, every few attempts and at the end, under each protocol from the same settled start."
    config: grasp.tray
    path: ${paths.grasp_tray_figures}/tray_snapshots.png
  - number: "T2"
    title: Instruments left against attempts
    caption: "Instruments left on the tray after each attempt: the mean over trays per protocol, with the band from the 10th to the 90th percentile of trays."
    config: grasp.tray
    path: ${paths.grasp_tray_figures}/tray_remaining.png
# The claims figure, atop the report (written by stage claims: rsn.report.claims_figure).
claims_figure:
  number: "C"
  title: The paper's level claims
  caption: "Every claim of the paper that states a level (a rate, a max F1, an accuracy), one row each: the paper's number (open diamond) and ours with its 95% interval, coloured by the claim's verdict (green reproduced, red not reproduced, amber inconclusive). The orderings and mechanisms are in the table below."
  config: report.paper
  path: ${paths.claims_figure}
