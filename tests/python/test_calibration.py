"""pcr_studies.calibration: synthetic samples of a perturbed PACOMA through `pcr calibrate`, the fit
within its interval of the truth, and the plot of the pose errors before and after.

Needs the `pcr` CLI (conftest.fresh_pcr_cli builds it when stale) and matplotlib.
"""
import json

from pcr_studies import calibration


def test_fit_and_plot_of_a_perturbed_pacoma(tmp_path, fresh_pcr_cli):
    truth = json.loads(calibration._pcr(["robot", "show", "pacoma"]))
    for leg in truth["legs"]:
        leg["rod"]["E"] *= 1.04
    truth["platform_mass"] = 0.3
    (tmp_path / "truth.json").write_text(json.dumps(truth))
    with open(tmp_path / "samples.csv", "w") as f:
        calibration._pcr(["calibrate", "--robot", str(tmp_path / "truth.json"), "--synthesize", "12",
                          "--load", "5,0.3", "--spread", "0.04,0.2"], stdout=f)
    report = json.loads(calibration._pcr([
        "calibrate", "--data", str(tmp_path / "samples.csv"), "--fit", "E,mass",
        "--residuals", str(tmp_path / "residuals.csv")]))
    for p in report["parameters"]:
        t = calibration.truth_value(p["name"], truth, [0.0] * 6)
        assert abs(p["value"] - t) <= 3 * p["std_error"], p
    assert report["after"]["position_rms"] < report["before"]["position_rms"] / 5
    cols = calibration.read_residuals(tmp_path / "residuals.csv")
    assert len(cols["sample"]) == 12 and "after_rz" in cols
    png = tmp_path / "errors.png"
    calibration.plot_residuals(tmp_path / "residuals.csv", png, "test")
    assert png.stat().st_size > 1000
