"""The paper's five classifiers, scikit-learn defaults, behind a per-feature standardisation.

"The features were classified using five classifiers, including linear SVM, rbf-kernel SVM,
Decision Tree, Random Forest and Adaboost ... The default hyper-parameters were used", and
"The one-vs-all classification strategy was used to enable a multiclass recognition". The SVMs
are binary machines (libsvm's own multiclass scheme is one-vs-one), so they are wrapped one-vs-
rest; the trees, the forest and AdaBoost (SAMME) are multiclass by construction. The scaler is
the pipeline's first step, so it is fitted on the training folds only.
"""

from __future__ import annotations

import numpy as np
from sklearn.base import ClassifierMixin
from sklearn.ensemble import AdaBoostClassifier, RandomForestClassifier
from sklearn.multiclass import OneVsRestClassifier
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import SVC
from sklearn.tree import DecisionTreeClassifier

CLASSIFIERS = ("linear_svm", "rbf_svm", "decision_tree", "random_forest", "adaboost")


def _estimator(name: str, random_state: int) -> ClassifierMixin:
    if name == "linear_svm":
        return OneVsRestClassifier(SVC(kernel="linear"))
    if name == "rbf_svm":
        return OneVsRestClassifier(SVC(kernel="rbf"))
    if name == "decision_tree":
        return DecisionTreeClassifier(random_state=random_state)
    if name == "random_forest":
        return RandomForestClassifier(random_state=random_state)
    if name == "adaboost":
        return AdaBoostClassifier(random_state=random_state)
    raise ValueError(f"unknown classifier {name!r}; known: {', '.join(CLASSIFIERS)}")


def make_classifier(name: str, *, random_state: int) -> Pipeline:
    """Standardisation then classifier `name` (one of :data:`CLASSIFIERS`), unfitted.

    Parameters
    ----------
    name : str
        ``linear_svm``, ``rbf_svm``, ``decision_tree``, ``random_forest`` or ``adaboost``.
    random_state : int, keyword-only
        Seed of the randomised learners (the SVMs are deterministic).

    Returns
    -------
    sklearn.pipeline.Pipeline
        ``StandardScaler`` (zero mean, unit variance per feature dimension) → classifier.
    """
    return Pipeline(
        [("standardise", StandardScaler()), ("classify", _estimator(name, random_state))]
    )


class RbfOvrPredictor:
    """A fitted ``rbf_svm`` pipeline reduced to arrays, for predicting one image at a time.

    scikit-learn's per-call overhead (input validation in the pipeline, one libsvm call per
    one-vs-rest machine) costs milliseconds for a single sample; the same decision functions
    in NumPy, with every machine's support vectors in one matrix, cost a fraction of that.
    Predictions equal the pipeline's (up to floating-point ties).

    Parameters
    ----------
    pipeline : sklearn.pipeline.Pipeline
        ``make_classifier("rbf_svm", ...)``, fitted.
    """

    def __init__(self, pipeline: Pipeline) -> None:
        scaler, ovr = pipeline.named_steps["standardise"], pipeline.named_steps["classify"]
        machines = ovr.estimators_
        if not all(isinstance(m, SVC) and m.kernel == "rbf" for m in machines):
            raise ValueError("RbfOvrPredictor needs a fitted make_classifier('rbf_svm') pipeline")
        self._mean = scaler.mean_
        self._scale = scaler.scale_
        self._vectors = np.concatenate([m.support_vectors_ for m in machines])
        self._squared = np.einsum("ij,ij->i", self._vectors, self._vectors)
        self._coefficients = np.concatenate([m.dual_coef_.ravel() for m in machines])
        per_machine = [len(m.support_) for m in machines]
        self._owner = np.repeat(np.arange(len(machines)), per_machine)
        self._gamma = np.repeat([m._gamma for m in machines], per_machine)
        self._intercepts = np.array([m.intercept_[0] for m in machines])
        self.classes_ = ovr.classes_

    def predict_one(self, features: np.ndarray) -> int:
        """The class of one ``(D,)`` feature vector."""
        z = (features - self._mean) / self._scale
        distances = self._squared - 2.0 * (self._vectors @ z) + z @ z
        weighted = self._coefficients * np.exp(-self._gamma * distances)
        scores = np.bincount(self._owner, weighted, minlength=len(self._intercepts))
        return int(self.classes_[np.argmax(scores + self._intercepts)])
