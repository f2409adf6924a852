// The report's behaviour: slider and toggle between renders, filters, sort, keys.
// Plain JavaScript, no network; scene text is never read as markup.
(function () {
  "use strict";
  const scenes = Array.from(document.querySelectorAll("section.scene"));
  const main = document.getElementById("scenes");
  const failedOnly = document.getElementById("failed-only");
  const search = document.getElementById("search");
  const sort = document.getElementById("sort");
  const count = document.getElementById("shown-count");

  // Slider: the tracer's image covers the part left of the line.
  scenes.forEach(function (s) {
    const compare = s.querySelector(".compare");
    const over = s.querySelector("img.over");
    const slider = s.querySelector(".slider");
    const toggle = s.querySelector(".toggle");
    slider.addEventListener("input", function () {
      over.style.clipPath = "inset(0 " + (100 - Number(slider.value)) + "% 0 0)";
    });
    const modes = ["slider", "tracer", "reference"];
    toggle.addEventListener("click", function () { cycle(compare, toggle, modes); });
  });

  function cycle(compare, toggle, modes) {
    const now = modes.find(function (m) { return compare.classList.contains("show-" + m); }) || "slider";
    const next = modes[(modes.indexOf(now) + 1) % modes.length];
    modes.forEach(function (m) { compare.classList.remove("show-" + m); });
    if (next !== "slider") compare.classList.add("show-" + next);
    toggle.textContent = "toggle: " + next;
  }

  function visible() { return scenes.filter(function (s) { return !s.classList.contains("hidden"); }); }

  function applyFilters() {
    const words = search.value.trim().toLowerCase();
    scenes.forEach(function (s) {
      const hideFailed = failedOnly.checked && s.dataset.passed === "true";
      const hideSearch = words !== "" && s.dataset.search.indexOf(words) < 0;
      s.classList.toggle("hidden", hideFailed || hideSearch);
    });
    count.textContent = visible().length + " of " + scenes.length + " scenes shown";
  }

  function applySort() {
    const key = sort.value === "worst"
      ? function (s) { return -Number(s.dataset.worst); }
      : function (s) { return Number(s.dataset.index); };
    scenes.slice().sort(function (a, b) { return key(a) - key(b); })
      .forEach(function (s) { main.appendChild(s); });
  }

  // Sections scroll to just below the sticky controls (their scroll-margin-top).
  const NAV_PX = 56;

  function step(delta) {
    const shown = visible();  // document order is display order, also after sorting
    if (shown.length === 0) return;
    const tops = shown.map(function (s) { return s.getBoundingClientRect().top - NAV_PX; });
    let index = -1;
    if (delta > 0) {
      index = tops.findIndex(function (t) { return t > 1; });
      if (index < 0) index = shown.length - 1;
    } else {
      tops.forEach(function (t, i) { if (t < -1) index = i; });
      if (index < 0) index = 0;
    }
    shown[index].scrollIntoView();
    history.replaceState(null, "", "#" + shown[index].id);
  }

  document.addEventListener("keydown", function (e) {
    if (e.target.tagName === "INPUT" || e.target.tagName === "SELECT") return;
    if (e.key === "j") step(1);
    else if (e.key === "k") step(-1);
    else if (e.key === "t") {
      const target = visible().find(function (s) { return s.getBoundingClientRect().bottom > 60; });
      if (target) target.querySelector(".toggle").click();
    }
  });
  failedOnly.addEventListener("change", applyFilters);
  search.addEventListener("input", applyFilters);
  sort.addEventListener("change", applySort);
  applyFilters();
})();
