// The key editor: every key the run takes, its value, and what the library's key table says of
// it. A change is tried as `--set key=value`; a refusal shows the library's message beside the
// field and leaves the vehicle as it was.

/** Fills `tbody` with `keys` (the vehicle's keys_json); `edits` maps key → value set;
 *  `tryEdit(key, value)` returns null or the library's message. */
export function fillEditor(tbody, keys, edits, tryEdit) {
  tbody.replaceChildren();
  for (const k of keys) {
    const tr = document.createElement("tr");
    tr.dataset.key = k.path;
    if (edits.has(k.path)) tr.classList.add("edited");
    const input = document.createElement("input");
    input.value = edits.get(k.path) ?? k.value;
    input.setAttribute("aria-label", k.path);
    input.name = k.path;
    const message = document.createElement("span");
    message.className = "field-error";
    input.addEventListener("change", () => {
      const error = tryEdit(k.path, input.value.trim());
      message.textContent = error ?? "";
      input.setAttribute("aria-invalid", error ? "true" : "false");
      if (!error) tr.classList.add("edited");
    });
    const valueCell = cell("");
    valueCell.append(input, message);
    const typical = Array.isArray(k.typical) ? `${k.typical[0]} to ${k.typical[1]}` : "";
    const need = k.need === "default" ? `default ${k.default}` : (k.need ?? "");
    tr.append(cell(k.path), valueCell, cell(k.unit ?? ""), cell(k.valid ?? ""), cell(typical),
      cell([k.meaning, need].filter(Boolean).join(" · "), "meaning"));
    tbody.append(tr);
  }
}

function cell(text, cls) {
  const td = document.createElement("td");
  td.textContent = text;
  if (cls) td.className = cls;
  return td;
}

/** Hides the rows whose key does not hold `filter`. */
export function filterEditor(tbody, filter) {
  for (const tr of tbody.rows) tr.hidden = filter !== "" && !tr.dataset.key.includes(filter);
}
