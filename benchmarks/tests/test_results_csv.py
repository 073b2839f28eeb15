from benchmarks.results_csv import append_rows, finished_keys


def test_append_rows_writes_the_header_once_and_finished_keys_reads_them(tmp_path):
    path = tmp_path / "sub" / "results.csv"
    assert finished_keys(path, lambda row: (row["variant"],)) == set()
    append_rows(path, ["variant", "seed"], [dict(variant="a", seed=0)])
    append_rows(path, ["variant", "seed"], [dict(variant="b", seed=1), dict(variant="b", seed=2)])
    assert path.read_text().splitlines() == ["variant,seed", "a,0", "b,1", "b,2"]
    assert finished_keys(path, lambda row: (row["variant"], int(row["seed"]))) == {("a", 0), ("b", 1), ("b", 2)}
