"""The paper's five classifiers, scikit-learn defaults, behind a per-feature standardisation.

"The features were classified using five classifiers, including linear SVM, rbf-kernel SVM,
Decision Tree, Random Forest and Adaboost ... The default hyper-parameters were used", and
"The one-vs-all classification strategy was used to enable a multiclass recognition". The SVMs
are binary machines (libsvm's own multiclass scheme is one-vs-one), so they are wrapped one-vs-
rest; the trees, the forest and AdaBoost (SAMME) are multiclass by construction. The scaler is
the pipeline's first step, so it is fitted on the training folds only.
"""

from __future__ import annotations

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
