"""The paper's five classifiers, scikit-learn defaults, behind a per-feature standardisation.

"The features were classified using five classifiers, including linear SVM, rbf-kernel SVM,
Decision Tree, Random Forest and Adaboost ... The default hyper-parameters were used", and
"The one-vs-all classification strategy was used to enable a multiclass recognition". The SVMs
are binary machines (libsvm's own multiclass scheme is one-vs-one), so they are wrapped one-vs-
rest; the trees, the forest and AdaBoost (SAMME) are multiclass by construction. The scaler is
the pipeline's first step, so it is fitted on the training folds only.

The SVMs are :class:`KernelOvrSVM`: the one-vs-rest machines of ``SVC(kernel="linear")`` or
``SVC(kernel="rbf")`` (``gamma="scale"``). For long features (HOG, ROI-HOG) the kernel matrix is
computed once, in BLAS, and shared by every machine (``SVC(kernel="precomputed")``), where
libsvm would evaluate each kernel entry in its own loop for each machine. The machines solve the
same problems; their kernel entries differ from libsvm's only in the last bits (bench_speed
checks that every prediction of a fold is the same, a test that it is on synthetic data).
"""

from __future__ import annotations

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.ensemble import AdaBoostClassifier, RandomForestClassifier
from sklearn.multiclass import OneVsRestClassifier
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import SVC
from sklearn.tree import DecisionTreeClassifier

CLASSIFIERS = ("linear_svm", "rbf_svm", "decision_tree", "random_forest", "adaboost")

# Below this length libsvm's own kernel loop costs less than copying an n x n kernel matrix into
# each machine (one fold, one core: EFD, 12 values, ran 2.5 x slower precomputed; ROI-HOG, 360,
# 1.4 x faster; HOG, 1,728, 8-22 x faster: bench_speed).
PRECOMPUTE_MIN_DIMS = 256


class KernelOvrSVM(ClassifierMixin, BaseEstimator):
    """One-vs-rest ``SVC`` (scikit-learn defaults) with one kernel matrix for all its machines.

    Parameters
    ----------
    kernel : {"linear", "rbf"}
        ``"rbf"``: ``exp(-gamma |x - y|^2)``, ``gamma = 1 / (D * X.var())`` of the training
        matrix, scikit-learn's ``gamma="scale"``.

    Attributes
    ----------
    train_ : (n, D) float64
        The training rows (each machine's support vectors are rows of it, ``support_``).
    gamma_ : float
        The RBF width (1.0 for the linear kernel, unused).
    precomputed_ : bool
        Whether the machines were fitted on the kernel matrix (``D >=``
        :data:`PRECOMPUTE_MIN_DIMS`) or on the rows themselves.
    ovr_ : sklearn.multiclass.OneVsRestClassifier
        Of ``SVC``, fitted.
    classes_ : (c,) array
    """

    def __init__(self, kernel: str = "rbf") -> None:
        self.kernel = kernel

    def fit(self, X: np.ndarray, y: np.ndarray) -> KernelOvrSVM:
        """Fit every one-vs-rest machine on the kernel matrix of `X` ``(n, D)``."""
        if self.kernel not in ("linear", "rbf"):
            raise ValueError(f"KernelOvrSVM: kernel={self.kernel!r}; use 'linear' or 'rbf'")
        self.train_ = np.asarray(X, np.float64)
        variance = self.train_.var()
        self.gamma_ = 1.0 / (self.train_.shape[1] * variance) if variance != 0 else 1.0
        self._train_squared = np.einsum("ij,ij->i", self.train_, self.train_)
        self.precomputed_ = self.train_.shape[1] >= PRECOMPUTE_MIN_DIMS
        machine = SVC(kernel="precomputed" if self.precomputed_ else self.kernel)
        self.ovr_ = OneVsRestClassifier(machine).fit(self._machine_input(self.train_), y)
        self.classes_ = self.ovr_.classes_
        return self

    def gram(self, X: np.ndarray) -> np.ndarray:
        """``(m, n)`` kernel between the rows of `X` ``(m, D)`` and the training rows."""
        X = np.asarray(X, np.float64)
        product = X @ self.train_.T
        if self.kernel == "linear":
            return product
        squared = np.einsum("ij,ij->i", X, X)[:, None] + self._train_squared[None, :] - 2 * product
        return np.exp(-self.gamma_ * np.maximum(squared, 0.0))

    def decision_function(self, X: np.ndarray) -> np.ndarray:
        """``(m, c)`` one-vs-rest decision values."""
        return self.ovr_.decision_function(self._machine_input(X))

    def predict(self, X: np.ndarray) -> np.ndarray:
        """``(m,)`` classes."""
        return self.ovr_.predict(self._machine_input(X))

    def _machine_input(self, X: np.ndarray) -> np.ndarray:
        return self.gram(X) if self.precomputed_ else np.asarray(X, np.float64)


def _estimator(name: str, random_state: int) -> ClassifierMixin:
    if name == "linear_svm":
        return KernelOvrSVM(kernel="linear")
    if name == "rbf_svm":
        return KernelOvrSVM(kernel="rbf")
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
        scaler, svm = pipeline.named_steps["standardise"], pipeline.named_steps["classify"]
        if not (isinstance(svm, KernelOvrSVM) and svm.kernel == "rbf"):
            raise ValueError("RbfOvrPredictor needs a fitted make_classifier('rbf_svm') pipeline")
        machines = svm.ovr_.estimators_
        self._mean = scaler.mean_
        self._scale = scaler.scale_
        self._vectors = np.concatenate([svm.train_[m.support_] for m in machines])
        self._squared = np.einsum("ij,ij->i", self._vectors, self._vectors)
        self._coefficients = np.concatenate([m.dual_coef_.ravel() for m in machines])
        per_machine = [len(m.support_) for m in machines]
        self._owner = np.repeat(np.arange(len(machines)), per_machine)
        self._gamma = svm.gamma_
        self._intercepts = np.array([m.intercept_[0] for m in machines])
        self.classes_ = svm.classes_

    def predict_one(self, features: np.ndarray) -> int:
        """The class of one ``(D,)`` feature vector."""
        z = (features - self._mean) / self._scale
        distances = self._squared - 2.0 * (self._vectors @ z) + z @ z
        weighted = self._coefficients * np.exp(-self._gamma * distances)
        scores = np.bincount(self._owner, weighted, minlength=len(self._intercepts))
        return int(self.classes_[np.argmax(scores + self._intercepts)])
