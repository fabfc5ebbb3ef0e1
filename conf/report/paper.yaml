# The report: the paper's numbers beside ours, and the figures this pipeline reproduces.
# `key` and `spread` are dotted paths into the experiment's metrics JSON.
title: "Finding a Needle in a Haystack: the paper's numbers beside ours"
experiments:
  - name: Instrument pack segmentation (Figure 11, grouped 10-fold CV)
    metrics: ${paths.segmentation_reports}/metrics.json
    config: segmentation
    rows:
      - {label: "proposed: max F1", paper: 0.90, key: grouped.proposed.max_f1, spread: grouped.proposed.max_f1_std}
      - {label: "grabCut: max F1", paper: 0.84, key: grouped.grabcut.max_f1, spread: grouped.grabcut.max_f1_std}
      - {label: "snake: max F1", paper: 0.71, key: grouped.snake.max_f1, spread: grouped.snake.max_f1_std}
      - {label: "proposed: AUC", paper: null, key: grouped.proposed.auc}
      - {label: "grabCut: AUC", paper: null, key: grouped.grabcut.auc}
      - {label: "snake: AUC", paper: null, key: grouped.snake.auc}
      - {label: "proposed: max F1, ungrouped folds", paper: 0.90, key: ungrouped.proposed.max_f1, spread: ungrouped.proposed.max_f1_std}
      - {label: "mayo mask IoU vs the authors' masks", paper: null, key: mayo_iou}
  - name: Reactive vs open-loop grasping (Figure 13, 10 picks per instrument type)
    metrics: ${paths.grasp_reports}/metrics.json
    config: grasp
    rows:
      - {label: "RG pick success rate", paper: 0.92, key: rg.success_rate}
      - {label: "OLG pick success rate", paper: 0.64, key: olg.success_rate}
      - {label: "RG false-alarm rate", paper: 0.13, key: rg.false_alarm_rate}
      - {label: "OLG false-alarm rate", paper: 0.063, key: olg.false_alarm_rate}
      - {label: "paired one-tailed t-test p", paper: 0.029, key: p_value}
  - name: Instrument recognition (Figure 14, grouped 5-fold CV)
    metrics: ${paths.recognition_reports}/metrics.json
    config: recognition
    rows:
      - {label: "ROI-HOG + RBF SVM accuracy", paper: 0.948, key: accuracy.roi_hog.rbf_svm.mean, spread: accuracy.roi_hog.rbf_svm.std}
      - {label: "ROI-HOG + linear SVM accuracy", paper: null, key: accuracy.roi_hog.linear_svm.mean, spread: accuracy.roi_hog.linear_svm.std}
      - {label: "HOG + RBF SVM accuracy", paper: null, key: accuracy.hog.rbf_svm.mean, spread: accuracy.hog.rbf_svm.std}
      - {label: "EFD + RBF SVM accuracy", paper: null, key: accuracy.efd.rbf_svm.mean, spread: accuracy.efd.rbf_svm.std}
  - name: Data augmentation (our sets against the authors')
    metrics: ${paths.augment_reports}/segmentation.json
    config: augment
    rows:
      - {label: "segmentation samples", paper: 480, key: samples}
      - {label: "colour PSNR vs image_rotated (dB, mean)", paper: null, key: vs_published.color_psnr_db.mean}
      - {label: "label mean IoU vs image_rotated", paper: null, key: vs_published.label_mean_iou.mean}
figures: []
stages: [download, augment_segmentation, augment_recognition]
