"""zenith-report: the offline HTML report of a zenith-bench results folder."""
